// Lab 06 — the quadtree of tiles over a slice: pruning level by level, the bit-for-bit check of
// every sample against the whole program, and the figures (program length, tiles, wrong prunes).
#include "views.hpp"

#include "lab06.hpp"

#include "kit/background.hpp"
#include "kit/trace_health.hpp"
#include "kit/colormap.hpp"
#include "kit/task.hpp"
#include "kit/trace.hpp"
#include "kit/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace lab06 {

using kit::Image;
using kit::IntervalBox;
using kit::Program;

namespace {

// Whether a task's functions are done: they run without kit::NotImplemented (any other error
// is theirs, and shows where they are used).
template <class F> bool done(F&& f) {
    try {
        return kit::unfinished_task(f).empty();
    } catch (const std::exception&) { return true; }
}

// The interval pass of the pruning made of your lab06.t1 operators: the engine's eval_intervals
// (kit/interval.cpp) instruction for instruction, primitives from `primitive` (your t2 or the
// engine's), repetition from the engine (it needs round(), which t1 has no operator for).
void your_intervals(const std::vector<Program::Instr>& code, const IntervalBox& box,
                    std::vector<Interval>& val, std::vector<IntervalBox>& pt,
                    const kit::PrimitiveBoundFn* primitive) {
    using Op = Program::Op;
    int values = 1, points = 1;
    for (const Program::Instr& in : code) {
        const bool point_op = in.op == Op::translate || in.op == Op::rotate ||
                              in.op == Op::scale_point || in.op == Op::repeat;
        (point_op ? points : values) = std::max(point_op ? points : values, in.dst + 1);
    }
    const Interval u = Interval::unknown();
    val.assign(size_t(values), u);
    pt.assign(size_t(points), {u, u, u});
    pt[0] = box;
    const auto k = [](float c) { return Interval::point(c); };
    for (const Program::Instr& in : code) {
        const IntervalBox p = pt[size_t(in.point)];
        const Interval a = val[size_t(in.a)], b = val[size_t(in.b)], s = k(in.s);
        Interval& v = val[size_t(in.dst)];
        switch (in.op) {
        case Op::sphere:
        case Op::box:
        case Op::torus:
        case Op::cylinder:
        case Op::plane:
            v = primitive && *primitive ? (*primitive)(in, p) : kit::primitive_bound(in, p);
            break;
        case Op::min: v = imin(a, b); break;
        case Op::max: v = imax(a, b); break;
        case Op::subtract: v = imax(a, isub(k(0.0f), b)); break;
        case Op::smooth_min:
            if (!(in.s > 0.0f)) v = imin(a, b);
            else {
                const Interval h = idiv(imax(isub(s, iabs(isub(a, b))), k(0.0f)), s);
                v = isub(imin(a, b), imul(imul(imul(h, h), s), k(0.25f)));
            }
            break;
        case Op::translate:
            pt[size_t(in.dst)] = {isub(p.x, k(in.v.x)), isub(p.y, k(in.v.y)), isub(p.z, k(in.v.z))};
            break;
        case Op::rotate: {
            const kit::mat3 m = glm::transpose(in.m);  // Program::run's transpose(m) * p
            auto row = [&](int r) {
                return iadd(iadd(imul(k(m[0][r]), p.x), imul(k(m[1][r]), p.y)),
                            imul(k(m[2][r]), p.z));
            };
            pt[size_t(in.dst)] = {row(0), row(1), row(2)};
            break;
        }
        case Op::scale_point:
            pt[size_t(in.dst)] = {idiv(p.x, s), idiv(p.y, s), idiv(p.z, s)};
            break;
        case Op::scale_value: v = imul(a, s); break;
        case Op::repeat: {
            Program::Instr one = in;
            one.point = 0, one.dst = 1;
            std::vector<Interval> unused;
            std::vector<IntervalBox> q;
            kit::eval_intervals({one}, p, unused, q);
            pt[size_t(in.dst)] = q[1];
            break;
        }
        case Op::constant: v = s; break;
        // expression nodes: plain arithmetic in your interval operations
        case Op::var_x: v = p.x; break;
        case Op::var_y: v = p.y; break;
        case Op::var_z: v = p.z; break;
        case Op::add: v = iadd(a, b); break;
        case Op::sub: v = isub(a, b); break;
        case Op::mul: v = imul(a, b); break;
        case Op::neg: v = isub(k(0.0f), a); break;
        case Op::square: v = imax(imul(a, a), k(0.0f)); break;  // a * a is never below 0
        case Op::sqrt: v = isqrt(a); break;
        }
    }
}

}  // namespace

StudentRules student_rules() {
    StudentRules s;
    const Interval x = Interval::point(1), y = Interval::point(2);
    const IntervalBox unit = IntervalBox::of(vec3(0.0f), vec3(1.0f));
    const bool yours[3] = {
        done([&] {
            iadd(x, y), isub(x, y), imul(x, y), idiv(x, y), imin(x, y), imax(x, y), iabs(x),
                isqrt(x), ilength(x, y), ilength(x, y, x);
        }),
        done([&] {
            sphere_bound(unit, 1), box_bound(unit, vec3(1)), torus_bound(unit, {1, 0.5f});
        }),
        done([&] { choose_min(x, y), choose_max(x, y); })};
    if (!yours[0] && !yours[1] && !yours[2]) {
        s.unfinished = "lab06.t1, t2, t3";
        return s;
    }
    if (yours[0]) s.rules.intervals = your_intervals;
    if (yours[1])
        s.rules.primitive = [](const Program::Instr& in, const IntervalBox& p) {
            using Op = Program::Op;
            if (in.op == Op::sphere) return sphere_bound(p, in.s);
            if (in.op == Op::box) return box_bound(p, in.v);
            if (in.op == Op::torus) return torus_bound(p, {in.v.x, in.v.y});
            return kit::primitive_bound(in, p);  // cylinder, plane: the engine's
        };
    if (yours[2]) s.rules.min = choose_min, s.rules.max = choose_max;
    std::string mine, engine;
    for (int t = 0; t < 3; ++t) (yours[t] ? mine : engine) += " t" + std::to_string(t + 1);
    if (!engine.empty())
        s.note = " (engine:" + engine + ")",
        s.who = mine.substr(1) + " yours," + engine + " the engine's";
    return s;
}

kit::PruneRules midpoint_rules() {
    kit::PruneRules r;
    auto mid = [](Interval a) { return 0.5f * (a.lo + a.hi); };
    r.min = [mid](Interval a, Interval b) {
        return a.maybe_nan || b.maybe_nan ? Choice::both : mid(b) < mid(a) ? Choice::b : Choice::a;
    };
    r.max = [mid](Interval a, Interval b) {
        return a.maybe_nan || b.maybe_nan ? Choice::both : mid(a) < mid(b) ? Choice::b : Choice::a;
    };
    return r;
}

kit::SlicePlane top_slice(float height, float half, vec2 centre) {
    kit::SlicePlane plane;
    plane.origin = vec3(centre.x, height, centre.y);
    plane.axis_u = vec3(1, 0, 0), plane.axis_v = vec3(0, 0, -1);  // seen from above: x right, -z up
    plane.lo = vec2(-half), plane.hi = vec2(half);
    return plane;
}

namespace {
/// Grows [lo, hi] (x and z) to cover the cells of the square (centre c, half-size `half`) of the
/// plane y = `height` where the scene may come within `near` of the plane: the interval bound
/// over a cell drops it with everything inside, the other cells are split down to `depth`
/// levels, each pruning its parent's tape (so the small cells are cheap).
void footprint(const kit::Tape& tape, float height, vec2 c, float half, int depth, float near,
               vec2& lo, vec2& hi) {
    if (c.x - half >= lo.x && c.x + half <= hi.x && c.y - half >= lo.y && c.y + half <= hi.y)
        return;  // inside what is already found: cannot widen it
    kit::Interval range;
    const IntervalBox box =
        IntervalBox::of(vec3(c.x - half, height, c.y - half), vec3(c.x + half, height, c.y + half));
    const kit::Tape shorter = kit::prune(tape, box, &range);
    if (shorter.result < 0 || (!range.maybe_nan && range.lo > near)) return;  // nothing near here
    if (depth == 0) {
        lo = kit::min(lo, c - half), hi = kit::max(hi, c + half);
        return;
    }
    for (vec2 d : {vec2(-1, -1), vec2(1, -1), vec2(-1, 1), vec2(1, 1)})
        footprint(shorter, height, c + 0.5f * half * d, 0.5f * half, depth - 1, near, lo, hi);
}
}  // namespace

kit::SlicePlane default_slice(const kit::Scene& scene) {
    if (scene.name == "field") return top_slice(0.1f, 7.2f);  // just above the floor (y = 0)
    // Any other scene: through its camera's target, over the square of what the plane meets.
    // Searched within the camera's distance of the target, to cells of 1/256 of that square;
    // "meets" is "comes within 0.25", the slice's band spacing, so every shape keeps its first
    // band around it. A plane that meets nothing keeps a square of half-size 3 at the target.
    const vec3 t = scene.camera.target;
    const float search = std::max(1.0f, kit::length(scene.camera.eye - t));
    if (!std::isfinite(search)) return top_slice(t.y, 3.0f, {t.x, t.z});
    vec2 lo(INFINITY), hi(-INFINITY);
    footprint(kit::tape_of(Program(scene.root)), t.y, {t.x, t.z}, search, 8, 0.25f, lo, hi);
    if (!(lo.x <= hi.x && lo.y <= hi.y)) return top_slice(t.y, 3.0f, {t.x, t.z});
    return top_slice(t.y, 0.5f * std::max(hi.x - lo.x, hi.y - lo.y), 0.5f * (lo + hi));
}

// --- the quadtree --------------------------------------------------------------------------------

int Quadtree::max_depth(int n) {
    return std::max(0, int(std::floor(std::log2(double(std::max(n, 1))))));
}

namespace {
/// The box of the sample points of pixels [x0, x1) x [y0, y1): every coordinate of a sample is
/// monotone in its pixel index, so the corners' samples bound it.
IntervalBox sample_box(const kit::SlicePlane& plane, int n, int x0, int y0, int x1, int y1) {
    vec3 lo(INFINITY), hi(-INFINITY);
    for (int x : {x0, x1 - 1})
        for (int y : {y0, y1 - 1}) {
            vec3 p = plane.pixel_point(x, y, n, n);
            lo = kit::min(lo, p), hi = kit::max(hi, p);
        }
    return IntervalBox::of(lo, hi);
}
}  // namespace

Quadtree::Quadtree(const Program& program, const kit::SlicePlane& plane_, int n_,
                   const kit::PruneRules* rules_)
    : full(kit::tape_of(program)), plane(plane_), n(n_), rules(rules_) {
    for (const Program::Instr& in : full.code) {
        bool point_op = in.op == Program::Op::translate || in.op == Program::Op::rotate ||
                        in.op == Program::Op::scale_point || in.op == Program::Op::repeat;
        (point_op ? points : values) = std::max(point_op ? points : values, in.dst + 1);
    }
    Level root;
    Tile t{0, 0, n, n, {}};
    IntervalBox box = sample_box(plane, n, 0, 0, n, n);
    t.tape = rules ? kit::prune(full, box, *rules, &t.range) : kit::prune(full, box, &t.range);
    root.tiles.push_back(std::move(t));
    root.interval_nodes = full.size();
    levels.push_back(std::move(root));
}

void Quadtree::refine() {
    const Level& parent = levels.back();
    const int depth = parent.depth + 1, k = 1 << depth;
    if (depth > max_depth(n)) return;
    Level level;
    level.depth = depth;
    level.tiles.resize(size_t(k) * k);
    std::atomic<long> interval_nodes{0};
    kit::parallel_tiles(k, k, 8, 0, [&](int i0, int j0, int i1, int j1) {
        long nodes = 0;
        for (int j = j0; j < j1; ++j)
            for (int i = i0; i < i1; ++i) {
                Tile& t = level.tiles[size_t(j) * k + i];
                t = {int(long(n) * i / k),
                     int(long(n) * j / k),
                     int(long(n) * (i + 1) / k),
                     int(long(n) * (j + 1) / k),
                     {}};
                const Tile& up = parent.tiles[size_t(j / 2) * (k / 2) + i / 2];
                if (t.x1 <= t.x0 || t.y1 <= t.y0) continue;
                IntervalBox box = sample_box(plane, n, t.x0, t.y0, t.x1, t.y1);
                t.tape = rules ? kit::prune(up.tape, box, *rules, &t.range)
                               : kit::prune(up.tape, box, &t.range);
                nodes += up.tape.size();
            }
        interval_nodes += nodes;
    });
    level.interval_nodes = interval_nodes;
    levels.push_back(std::move(level));
}

// --- the slice with every tile's program ------------------------------------------------------

Image reference_slice(const Program& program, const kit::SlicePlane& plane, int n) {
    return kit::sample_slice(program, plane, n, n);
}

SliceRun run_level(const Quadtree& tree, int depth, const Image& reference) {
    const Level& level = tree.levels.at(size_t(depth));
    const int n = tree.n, k = 1 << depth;
    SliceRun r{Image(n, n, 1), Image(n, n, 1), Image(n, n, 1)};
    std::atomic<long> nodes{0}, wrong{0};
    std::atomic<int> longest{0};
    kit::parallel_tiles(k, k, 4, 0, [&](int i0, int j0, int i1, int j1) {
        long my_nodes = 0, my_wrong = 0;
        int my_longest = 0;
        for (int j = j0; j < j1; ++j)
            for (int i = i0; i < i1; ++i) {
                const Tile& t = level.tiles[size_t(j) * k + i];
                my_longest = std::max(my_longest, t.tape.size());
                for (int y = t.y0; y < t.y1; ++y) {
                    kit::cancel_point();  // a coarse level's tile is the whole slice: long
                    for (int x = t.x0; x < t.x1; ++x) {
                        vec3 p = tree.plane.pixel_point(x, y, n, n);
                        float d = t.tape.result < 0 ? INFINITY
                                                    : Program::run(t.tape.code, t.tape.result,
                                                                   tree.values, tree.points, p);
                        float ref = reference.at(x, y);
                        bool differs = std::memcmp(&d, &ref, sizeof d) != 0;
                        r.values.at(x, y) = d;
                        r.length.at(x, y) = float(t.tape.size());
                        r.wrong.at(x, y) = differs ? 1.0f : 0.0f;
                        my_nodes += t.tape.size(), my_wrong += differs;
                    }
                }
            }
        nodes += my_nodes, wrong += my_wrong;
        int seen = longest.load();
        while (my_longest > seen && !longest.compare_exchange_weak(seen, my_longest)) {}
    });
    r.node_evaluations = nodes, r.wrong_pixels = wrong, r.max_length = longest;
    r.mean_length = double(r.node_evaluations) / (double(n) * n);
    return r;
}

// --- figures -------------------------------------------------------------------------------------

kit::ColorScale length_scale(int full_length) {
    return {1.0f, float(std::max(full_length, 2)), kit::Colormap::viridis, true};
}

namespace {
/// Tile edges (a darker line on each tile's top and left side) over an RGB image.
void draw_edges(Image& img, const Level& level) {
    for (const Tile& t : level.tiles) {
        if (t.x1 - t.x0 < 6) return;  // every tile of a level has about the same size
        for (int x = t.x0; x < t.x1; ++x) img.set_rgb(x, t.y0, img.rgb(x, t.y0) * 0.35f);
        for (int y = t.y0 + 1; y < t.y1; ++y) img.set_rgb(t.x0, y, img.rgb(t.x0, y) * 0.35f);
    }
}
std::string one_decimal(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, v < 100 ? "%.1f" : "%.0f", v);
    return buf;
}
}  // namespace

Image length_image(const Quadtree& tree, int depth, const SliceRun& run,
                   const kit::ColorScale& scale) {
    Image img = kit::apply_colormap(run.length, scale);
    draw_edges(img, tree.levels.at(size_t(depth)));
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            if (run.wrong.at(x, y) != 0.0f) img.set_rgb(x, y, vec3(1.0f, 0.0f, 0.0f));
    return img;
}

kit::Canvas level_figure(const Program& program, const Quadtree& engine, const Quadtree* yours,
                         const StudentRules& student, int depth, const Image& reference,
                         const std::string& scene_name, std::string* summary) {
    const kit::ColorScale scale = length_scale(program.size());
    const int n = engine.n, tiles = 1 << (2 * depth);
    Image field = kit::colour_slice(reference, 0.25f, engine.plane.pixel_size(n));
    draw_edges(field, engine.levels.at(size_t(depth)));
    SliceRun e = run_level(engine, depth, reference);
    char y[32];
    std::snprintf(y, sizeof y, "%.3g", engine.plane.origin.y);
    kit::Panel slice{scene_name + ", slice y = " + y, field};
    kit::Panel mine{"yours",
                    {},
                    student.unfinished.empty() ? ""
                                               : student.unfinished + ": any one fills this panel"};
    std::string caption = "level " + std::to_string(depth) + ": " + std::to_string(tiles) +
                          (tiles == 1 ? " tile" : " tiles") +
                          ".  Node evaluations per sample: whole program " +
                          std::to_string(program.size());
    std::string verdict;
    if (yours && student.unfinished.empty()) {
        SliceRun y = run_level(*yours, depth, reference);
        mine.title = std::string(student.who.empty() ? "yours" : "yours + engine") + ": mean " +
                     one_decimal(y.mean_length) + ", max " + std::to_string(y.max_length);
        mine.image = length_image(*yours, depth, y, scale);
        caption += ", yours " + one_decimal(y.mean_length) +
                   (student.who.empty() ? "" : " (" + student.who + ")");
        verdict = y.wrong_pixels
                      ? ".  WRONG PRUNES (red): " + std::to_string(y.wrong_pixels) + " samples"
                      : ".  Yours: 0 wrong samples";
    }
    caption += ", engine " + one_decimal(e.mean_length) + verdict +
               (e.wrong_pixels ? ".  ENGINE WRONG: " + std::to_string(e.wrong_pixels) : "");
    if (summary)
        *summary = "nodes/sample " + one_decimal(e.mean_length) + " (max " +
                   std::to_string(e.max_length) + ") of " + std::to_string(program.size()) + ": " +
                   one_decimal(program.size() / std::max(e.mean_length, 1e-9)) + "x fewer";
    kit::Panel eng{"engine: mean " + one_decimal(e.mean_length) + ", max " +
                       std::to_string(e.max_length),
                   length_image(engine, depth, e, scale), "", scale, "length"};
    return kit::draw_panels({slice, mine, eng}, {440, 440}, caption);
}

int primitive_count(const std::vector<Program::Instr>& code) {
    using Op = Program::Op;
    int n = 0;
    for (const Program::Instr& in : code)
        n += in.op == Op::sphere || in.op == Op::box || in.op == Op::torus ||
             in.op == Op::cylinder || in.op == Op::plane;
    return n;
}

kit::Canvas trace_figure(const kit::Scene& scene) {
    Program program(scene.root);
    kit::TraceSettings ts;
    ts.light = scene.light, ts.prune = true, ts.epsilon = kit::scene_epsilon(scene.camera);
    kit::TraceImages t = kit::render_packets(program, scene.camera, ts);
    float most = 1.0f;
    for (float s : t.steps.pixels) most = std::max(most, s);
    kit::ColorScale steps{0.0f, most, kit::Colormap::magma, false};
    kit::Panel shaded{"engine tracer, pruned per tile", t.shaded};
    kit::Panel length{"program length",
                      kit::apply_colormap(t.program_length, length_scale(program.size())), "",
                      length_scale(program.size()), "nodes"};
    kit::Panel step{"steps", kit::apply_colormap(t.steps, steps), "", steps, "steps"};
    double unpruned = double(t.evaluations) * program.size();
    std::string caption =
        "scene '" + scene.name + "': " + one_decimal(double(t.node_evaluations) / 1e6) +
        " M node evaluations with pruning, " + one_decimal(unpruned / 1e6) + " M without (" +
        one_decimal(unpruned / std::max(1.0, double(t.node_evaluations))) + "x fewer)";
    return kit::draw_panels({shaded, length, step}, {scene.camera.width, scene.camera.height},
                            caption);
}

kit::Canvas product_figure() {
    // 7 x 7 tiles of [-1, 1]^2: the middle row and column straddle zero, and the tiles of the
    // quadrants where x and y differ in sign need the corners lo * hi and hi * lo. 480 x 480
    // pixels, each tested against its tile's range.
    constexpr int kPixels = 480, kTiles = 7;
    const kit::ivec2 size(kPixels);
    kit::Panel panel{"x * y by your imul, on tiles of [-1, 1]^2", Image(kPixels, kPixels, 3)};
    long missed = 0;
    try {
        for (int ty = 0; ty < kTiles; ++ty)
            for (int tx = 0; tx < kTiles; ++tx) {
                auto edge = [](int i) { return -1.0f + 2.0f * float(i) / float(kTiles); };
                const Interval x{edge(tx), edge(tx + 1), false}, y{edge(ty), edge(ty + 1), false};
                const Interval r = imul(x, y);
                const vec3 colour = r.maybe_nan   ? vec3(0.5f)
                                    : r.hi < 0.0f ? vec3(0.23f, 0.35f, 0.75f)  // proven < 0
                                    : r.lo > 0.0f ? vec3(0.93f, 0.55f, 0.2f)   // proven > 0
                                                  : vec3(0.75f);               // either
                const int x0 = tx * kPixels / kTiles, x1 = (tx + 1) * kPixels / kTiles;
                const int y0 = ty * kPixels / kTiles, y1 = (ty + 1) * kPixels / kTiles;
                for (int py = y0; py < y1; ++py)
                    for (int px = x0; px < x1; ++px) {
                        const float u = -1.0f + 2.0f * (float(px) + 0.5f) / kPixels,
                                    v = -1.0f + 2.0f * (float(py) + 0.5f) / kPixels;
                        const bool wrong = !r.contains(u * v);
                        missed += wrong;
                        const bool border = px == x0 || py == y0;
                        panel.image.set_rgb(px, kPixels - 1 - py,
                                            wrong    ? vec3(0.85f, 0.1f, 0.1f)
                                            : border ? colour * 0.6f
                                                     : colour);
                    }
            }
    } catch (const kit::NotImplemented& e) { panel.unfinished = e.task(); }
    const std::string caption =
        panel.unfinished.empty()
            ? "blue < 0, orange > 0, grey: either, red: missed " + std::to_string(missed)
            : "imul is lab06.t1";
    return kit::draw_panels({panel}, size, caption);
}

}  // namespace lab06
