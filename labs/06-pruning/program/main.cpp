// Lab 06 — leaving out what a scene does not need: the program. A slice of the scene refined as
// a quadtree of tiles, each running a program pruned with your rules (lab06.cpp) beside the
// engine's, checked bit for bit; and the engine's pruned tracer with its program-length heatmap.
#include "lab06.hpp"
#include "prospero.hpp"
#include "report.hpp"
#include "views.hpp"

#include "kit/background.hpp"
#include "kit/cli.hpp"
#include "kit/colormap.hpp"
#include "kit/render2d.hpp"
#include "kit/trace_health.hpp"
#include "kit/trace.hpp"
#include "kit/figure.hpp"
#include "kit/scenes.hpp"
#include "kit/vm_file.hpp"
#include "kit/window.hpp"

#include <filesystem>
#include <iostream>
#include <memory>
#include <map>
#include <mutex>
#include <optional>
#include <cairo.h>
#include <cstdio>

using namespace kit;

namespace {

const LabInfo kInfo{
    "lab06-pruning",
    "Lab 06 — leaving out what a scene does not need",
    "Slices the scene (default: the 289-primitive field, from above, just over the floor) and\n"
    "refines it as a quadtree of tiles: each tile runs the program pruned over its box with your\n"
    "rules (labs/06-pruning/lab06.cpp) beside the engine's, coloured by program length; every\n"
    "sample is compared bit for bit with the whole program, and a wrong prune shows red. Tab: the\n"
    "engine's pruned tracer, its program-length heatmap beside its step counts. With a .vm\n"
    "expression (--scene labs/06-pruning/prospero.vm, the Prospero challenge), the 2D renderer's\n"
    "quadtree over the text instead of the slice, one level per Space.",
    "field",
    "out/lab06",
    {"Tab  the tiles / the 3D tracer", "+/-  move the slice plane up / down (0.05, tiles)",
     "wheel, drag, arrows  zoom and pan the tiles", "hover  f, the tile's range, kept primitives",
     "Y, D  yours / the engine's / the tiles where they disagree", "R  reset"}};

constexpr int kSamples = 512;  // the slice is kSamples x kSamples
constexpr int kMaxDepth = 7;   // 128 x 128 tiles of 4 x 4 samples

// Everything the slice view needs for one scene and plane; rebuilt when either changes.
struct Slice {
    Program program;
    lab06::StudentRules student = lab06::student_rules();
    Image reference;
    lab06::Quadtree engine, yours;
    Slice(const Scene& scene, const SlicePlane& plane)
        : program(scene.root), reference(lab06::reference_slice(program, plane, kSamples)),
          engine(program, plane, kSamples, nullptr),
          yours(program, plane, kSamples, &student.rules) {}
    void reach(int depth) {  // builds the levels up to depth
        while (int(engine.levels.size()) <= depth) engine.refine();
        if (!student.unfinished.empty()) return;
        while (int(yours.levels.size()) <= depth) yours.refine();
    }
    std::string summary;  // the HUD's account of the last figure
    Canvas figure(int depth, const std::string& name) {
        reach(depth);
        return lab06::level_figure(program, engine, student.unfinished.empty() ? &yours : nullptr,
                                   student, depth, reference, name, &summary);
    }
};

struct State {
    Scene scene;
    bool trace = false;
    int depth = 0;
    SlicePlane plane;       // +/- moves it up and down
    bool prospero = false;  // a .vm expression: the Prospero view instead of the slice
};

State initial(const LabOptions& o) {
    State s{options_scene(o)};
    s.prospero = is_vm_path(o.scene);
    if (!s.prospero) s.plane = lab06::default_slice(s.scene);
    return s;
}

int headless_prospero(const LabOptions& o, const State& s) {
    lab06::ProsperoView view(load_vm(o.scene), s.scene.name);
    for (int d = 0; d <= view.kLevels; ++d) {
        progress(d + 1, view.kLevels + 2, "drawing lab06_prospero_level_" + std::to_string(d));
        view.figure(d).write_png(o.out + "/lab06_prospero_level_" + std::to_string(d) + ".png");
    }
    write_image(o.out + "/lab06_prospero_text.png", view.reference.inside_image());
    write_image(o.out + "/lab06_prospero_field.png", view.reference.field_image());
    progress(view.kLevels + 2, view.kLevels + 2,
             "drawing lab06_trace (the engine's pruned tracer)");
    lab06::trace_figure(s.scene).write_png(o.out + "/lab06_trace.png");
    std::cout << "lab06: figures written to " << o.out << "/\n";
    return 0;
}

int headless(const LabOptions& o, const State& s) {
    std::filesystem::create_directories(o.out);
    if (s.prospero) return headless_prospero(o, s);
    Slice slice(s.scene, s.plane);
    for (int d = 0; d <= kMaxDepth; ++d) {
        progress(d + 1, kMaxDepth + 2, "drawing lab06_level_" + std::to_string(d));
        slice.figure(d, s.scene.name)
            .write_png(o.out + "/lab06_level_" + std::to_string(d) + ".png");
    }
    progress(kMaxDepth + 2, kMaxDepth + 2, "drawing lab06_trace (the engine's pruned tracer)");
    lab06::trace_figure(s.scene).write_png(o.out + "/lab06_trace.png");
    lab06::product_figure().write_png(o.out + "/lab06_products.png");  // ranges across zero
    std::cout << "lab06: figures written to " << o.out << "/\n";
    return 0;
}

// --- the window ------------------------------------------------------------------------------
// The slice (or a .vm expression's Prospero quadtree) a level a step, and the engine's 3D
// tracer with pruning. Everything that runs your rules and every render is a background job.

/// A tile of one level as the inspector and the code panel show it.
struct TileInfo {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int length = 0, primitives = 0;
    Interval range;
};

/// One level of the slice's quadtree, yours and the engine's, at n x n samples.
struct SliceLevel {
    int n = 0, depth = 0, asked = 0;  ///< depth: the level shown (a coarse pass has fewer)
    SlicePlane plane;
    Image field, engine, yours, difference;  ///< RGB
    Image values;                            ///< f at every sample (the whole program's)
    std::vector<TileInfo> engine_tiles, yours_tiles;
    int full_length = 0, full_primitives = 0;
    lab06::SliceRun engine_run, yours_run;
    long disagree = 0;  ///< tiles whose program differs in length, or with wrong samples
    int most_disagree = 0;
    std::string unfinished, who;
};

std::vector<TileInfo> tile_infos(const lab06::Level& level) {
    std::vector<TileInfo> out;
    out.reserve(level.tiles.size());
    for (const lab06::Tile& t : level.tiles)
        out.push_back(
            {t.x0, t.y0, t.x1, t.y1, t.tape.size(), lab06::primitive_count(t.tape.code), t.range});
    return out;
}

/// The whole program's slices sampled so far, shared by the level jobs (one runs at a time), so
/// that a step does not sample the whole program again.
struct ReferenceCache {
    std::mutex mutex;
    std::map<std::string, std::shared_ptr<const Image>> slices;
    std::shared_ptr<const Image> get(const Program& program, const SlicePlane& plane, int n,
                                     const std::string& scene) {
        char key[160];
        std::snprintf(key, sizeof key, "%s|%.6g|%.6g|%.6g|%d", scene.c_str(),
                      double(plane.origin.x), double(plane.origin.y), double(plane.origin.z), n);
        {
            std::lock_guard<std::mutex> lock(mutex);
            if (auto it = slices.find(key); it != slices.end()) return it->second;
        }
        auto slice = std::make_shared<const Image>(lab06::reference_slice(program, plane, n));
        std::lock_guard<std::mutex> lock(mutex);
        if (slices.size() >= 9) slices.clear();  // three planes' worth of the three sizes
        return slices[key] = slice;
    }
};

SliceLevel make_level(const Scene& scene, const SlicePlane& plane, int depth, int n,
                      ReferenceCache& cache) {
    SliceLevel L;
    L.n = n, L.asked = depth, L.plane = plane;
    L.depth = std::min(depth, lab06::Quadtree::max_depth(n));
    const Program program(scene.root);
    const auto shared_reference = cache.get(program, plane, n, scene.name);
    const Image& reference = *shared_reference;
    const lab06::StudentRules student = lab06::student_rules();
    L.unfinished = student.unfinished, L.who = student.who;
    // The engine's quadtree first, then yours, each timed for the "has not returned" banner.
    lab06::Quadtree engine = kit::engine_part([&] {
        lab06::Quadtree q(program, plane, n, nullptr);
        while (int(q.levels.size()) <= L.depth) q.refine();
        return q;
    });
    L.full_length = program.size(), L.full_primitives = lab06::primitive_count(engine.full.code);
    const ColorScale scale = lab06::length_scale(program.size());
    L.engine_run = lab06::run_level(engine, L.depth, reference);
    L.engine = lab06::length_image(engine, L.depth, L.engine_run, scale);
    L.engine_tiles = tile_infos(engine.levels[size_t(L.depth)]);
    L.values = L.engine_run.values;
    L.field = kit::colour_slice(reference, 0.25f, plane.pixel_size(n));
    const int k = 1 << L.depth;
    for (const TileInfo& t : L.engine_tiles) {  // tile edges over the field
        if (n / k < 6) break;
        for (int x = t.x0; x < t.x1; ++x) L.field.set_rgb(x, t.y0, L.field.rgb(x, t.y0) * 0.35f);
        for (int y = t.y0 + 1; y < t.y1; ++y)
            L.field.set_rgb(t.x0, y, L.field.rgb(t.x0, y) * 0.35f);
    }
    if (!student.unfinished.empty()) return L;
    lab06::Quadtree yours = kit::student_part([&] {
        lab06::Quadtree q(program, plane, n, &student.rules);
        while (int(q.levels.size()) <= L.depth) q.refine();
        return q;
    });
    L.yours_run = lab06::run_level(yours, L.depth, reference);
    L.yours = lab06::length_image(yours, L.depth, L.yours_run, scale);
    L.yours_tiles = tile_infos(yours.levels[size_t(L.depth)]);
    // Where they disagree: |your length - the engine's| per tile, red where a sample is wrong.
    for (size_t i = 0; i < L.yours_tiles.size(); ++i)
        L.most_disagree =
            std::max(L.most_disagree, std::abs(L.yours_tiles[i].length - L.engine_tiles[i].length));
    const ColorScale d{0.0f, float(std::max(L.most_disagree, 1)), Colormap::magma, false};
    L.difference = Image(n, n, 3);
    for (size_t i = 0; i < L.yours_tiles.size(); ++i) {
        const TileInfo &a = L.yours_tiles[i], &b = L.engine_tiles[i];
        bool wrong = false;
        for (int y = a.y0; y < a.y1; ++y)
            for (int x = a.x0; x < a.x1; ++x) wrong = wrong || L.yours_run.wrong.at(x, y) != 0.0f;
        const bool differs = a.length != b.length || wrong;
        L.disagree += differs;
        const vec3 c = differs ? colormap(d.map, d.to_unit(float(std::abs(a.length - b.length))))
                               : vec3(0.93f);
        for (int y = a.y0; y < a.y1; ++y)
            for (int x = a.x0; x < a.x1; ++x)
                L.difference.set_rgb(x, y, L.yours_run.wrong.at(x, y) != 0.0f ? vec3(1, 0, 0) : c);
    }
    return L;
}

/// The 3D view: the engine's tracer with pruning, at w x h.
struct TracePictures {
    Image shaded, length, steps;
    ColorScale length_scale, steps_scale;
    std::string caption;
};

TracePictures make_trace(Scene scene, int w, int h) {
    scene.camera.width = std::max(w, 8), scene.camera.height = std::max(h, 8);
    const Program program(scene.root);
    TraceSettings ts;
    ts.light = scene.light, ts.prune = true, ts.epsilon = scene_epsilon(scene.camera);
    const TraceImages t = render_packets(program, scene.camera, ts);
    TracePictures p;
    float most = 1.0f;
    for (float s : t.steps.pixels) most = std::max(most, s);
    p.steps_scale = {0.0f, most, Colormap::magma, false};
    p.length_scale = lab06::length_scale(program.size());
    p.shaded = t.shaded;
    p.length = apply_colormap(t.program_length, p.length_scale);
    p.steps = apply_colormap(t.steps, p.steps_scale);
    const double unpruned = double(t.evaluations) * program.size();
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "scene '%s': %.1f M node evaluations with pruning, %.1f M without (%.1fx fewer)",
                  scene.name.c_str(), double(t.node_evaluations) / 1e6, unpruned / 1e6,
                  unpruned / std::max(1.0, double(t.node_evaluations)));
    p.caption = buf;
    return p;
}

std::string num(double v, const char* format = "%.3g") {
    char buf[32];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
}

std::string interval_text(Interval r) {
    if (r.maybe_nan) return "unknown (maybe NaN)";
    return "[" + num(r.lo) + ", " + num(r.hi) + "]";
}

/// Zoom and pan of the 2D views: image pixel u shows at box.at + (u - origin) * k * zoom.
struct View2D {
    float zoom = 1.0f;
    vec2 origin{0.0f};
    vec2 to_image(const Box& b, int n, vec2 p) const {
        return origin + (p - b.at) / (b.size.x / float(n) * zoom);
    }
    void clamp_to(int n) {
        zoom = std::clamp(zoom, 1.0f, 64.0f);
        origin = clamp(origin, vec2(0.0f), vec2(float(n) - float(n) / zoom));
    }
};

/// An n x n image in a square box, zoomed and panned, clipped to the box.
void draw_zoomed(Canvas& c, const Image& img, const Box& b, const View2D& v) {
    if (img.empty()) return;
    const float k = b.size.x / float(img.width) * v.zoom;
    cairo_save(c.cr());
    cairo_rectangle(c.cr(), b.at.x, b.at.y, b.size.x, b.size.y);
    cairo_clip(c.cr());
    c.image(img, b.at - v.origin * k, vec2(float(img.width), float(img.height)) * k);
    cairo_restore(c.cr());
}

int program(const LabOptions& o) {
    State s = initial(o);
    if (o.mode == LabOptions::Mode::headless) return headless(o, s);
    if (o.mode == LabOptions::Mode::report) return lab06::run_report(o);

    const int deepest = s.prospero ? lab06::ProsperoView::kLevels : kMaxDepth;
    Background<SliceLevel> level_job;
    const auto references = std::make_shared<ReferenceCache>();
    Background<lab06::ProsperoView> prospero_job;
    Background<lab06::ProsperoView::Level> prospero_level;
    Background<TracePictures> trace_job;
    std::optional<kit::ExprTape> vm_tape;
    if (s.prospero) vm_tape = kit::ExprTape::of(load_vm(o.scene));  // parse errors: at start
    View2D zoom;
    vec2 drag_from(0.0f);
    bool panning = false;
    int pan_box = -1;  // the panel a drag started on
    Box boxes[2];      // the two square panels of the last frame
    int shown_n = 0;
    vec2 picked(-1.0f);  // image pixel of the tile the code panel shows (the last inspected)

    Lab lab;
    lab.input = [&](const Input& in) {
        const bool tiles = !s.trace;
        if (in.kind == Input::Kind::key) {
            if (in.key == Key::next_mode) {
                s.trace = !s.trace;
                notify(s.trace ? "3D: the engine's tracer with pruning" : "the tiles");
            } else if ((in.key == Key::plus || in.key == Key::minus) && tiles && !s.prospero) {
                s.plane.origin.y += in.key == Key::plus ? 0.05f : -0.05f;
                notify("slice plane y = " + num(s.plane.origin.y));
            } else if (in.key == Key::plus || in.key == Key::minus || in.key == Key::step ||
                       in.key == Key::step_back) {
                notify(s.trace ? "the 3D view has no steps and no plane: Tab goes to the tiles"
                               : "a .vm expression has no plane to move");
            } else if (tiles && (in.key == Key::left || in.key == Key::right || in.key == Key::up ||
                                 in.key == Key::down)) {
                const float d = 64.0f / zoom.zoom * (shown_n ? float(shown_n) / 512.0f : 1.0f);
                zoom.origin += in.key == Key::left    ? vec2(-d, 0)
                               : in.key == Key::right ? vec2(d, 0)
                               : in.key == Key::up    ? vec2(0, -d)
                                                      : vec2(0, d);
                zoom.clamp_to(std::max(shown_n, 1));
            } else if (in.key == Key::reset) {
                const bool trace = s.trace;
                s = initial(o);
                s.trace = trace;
                zoom = View2D{};
                notify("reset: level 0, the plane, zoom 1");
            }
        } else if (in.kind == Input::Kind::wheel && tiles && shown_n > 0) {
            for (const Box& b : boxes)
                if (b.contains(in.mouse)) {
                    const vec2 u = zoom.to_image(b, shown_n, in.mouse);
                    const float before = zoom.zoom;
                    zoom.zoom *= in.wheel > 0 ? 1.25f : 0.8f;
                    zoom.zoom = std::clamp(zoom.zoom, 1.0f, 64.0f);
                    zoom.origin = u - (in.mouse - b.at) / (b.size.x / float(shown_n) * zoom.zoom);
                    zoom.clamp_to(shown_n);
                    if (zoom.zoom == before)
                        notify(before == 1.0f ? "zoom at its smallest (1x)"
                                              : "zoom at its largest (64x)");
                    else notify("zoom " + num(zoom.zoom, "%.2g") + "x");
                }
        } else if (in.kind == Input::Kind::click) {
            drag_from = in.mouse;
            pan_box = boxes[0].contains(in.mouse) ? 0 : boxes[1].contains(in.mouse) ? 1 : -1;
            panning = tiles && pan_box >= 0;
        } else if (in.kind == Input::Kind::drag && panning && shown_n > 0) {
            zoom.origin -=
                (in.mouse - drag_from) / (boxes[pan_box].size.x / float(shown_n) * zoom.zoom);
            zoom.clamp_to(shown_n);
            drag_from = in.mouse;
        } else if (in.kind == Input::Kind::release) {
            panning = false;
        }
    };

    const std::vector<std::string> code = {"prune(tape, tile):",
                                           "  for each instruction i of tape:",
                                           "    r[i] = its interval over tile",
                                           "  for each min(a, b) in tape:",
                                           "    keep a if lo(r[b]) >= hi(r[a])",
                                           "    keep b if hi(r[b]) < lo(r[a])",
                                           "    else keep both (max: mirrored)",
                                           "  drop what no kept branch reads",
                                           "  cut tile in 4; prune(tape', q)"};

    lab.steps = [&]() -> Steps {
        if (s.trace) return {};
        Steps st;
        st.count = deepest;
        st.at = std::min(s.depth, deepest);
        st.unit = "one level of subdivision: every tile cut in four, each pruned from its parent";
        st.code = code;
        // The line lit is what the rule did to the tile shown (hovered, else the longest): its
        // interval decided it (line 2), branches were dropped (7), or both are kept (6).
        auto line_for = [&](bool decided, bool pruned) {
            return st.at == 0 && !decided ? 2 : decided ? 2 : pruned ? 7 : 6;
        };
        st.line = st.at == 0 ? 2 : 8;
        if (s.prospero) {
            st.code_title = "pruning, per tile (lab06.t3)";
            const auto v = prospero_job.latest();
            const int tiles = 1 << st.at;
            st.description = "Level " + std::to_string(st.at) + ": the image cut into " +
                             std::to_string(tiles) + " x " + std::to_string(tiles) +
                             " tiles; a tile decided inside or outside is not cut again.";
            if (!v) return st;
            const int x = int(picked.x), y = int(picked.y);
            const auto& tiles_shown = v->student.unfinished.empty() ? v->yours : v->engine;
            const kit::Tile2D* t =
                picked.x >= 0 ? lab06::ProsperoView::tile_at(tiles_shown, st.at,
                                                             x * v->n / std::max(shown_n, 1),
                                                             y * v->n / std::max(shown_n, 1))
                              : nullptr;
            if (t) {
                st.values.push_back({"tile", "px [" + std::to_string(t->x0) + "," +
                                                 std::to_string(t->x1) + ") x [" +
                                                 std::to_string(t->y0) + "," +
                                                 std::to_string(t->y1) + ")"});
                st.values.push_back(
                    {"state", t->state == kit::Tile2D::inside    ? "inside (f < 0 all over)"
                              : t->state == kit::Tile2D::outside ? "outside (f > 0 all over)"
                                                                 : "undecided"});
                st.values.push_back({"length", std::to_string(t->length) + " of " +
                                                   std::to_string(v->tape.size())});
                st.line = line_for(t->state != kit::Tile2D::ambiguous, t->length < v->tape.size());
            } else {
                st.values.push_back({"tile", "(hover a tile)"});
            }
            return st;
        }
        const auto L = level_job.latest();
        st.code_title = "pruning, per tile (lab06.t3)";
        const int k = 1 << st.at;
        st.description = st.at == 0
                             ? "Level 0: the whole slice is one tile, its program pruned over it."
                             : "Level " + std::to_string(st.at) + ": each tile cut in four (" +
                                   std::to_string(k) + " x " + std::to_string(k) +
                                   "), its program pruned from its parent's.";
        if (!L) return st;
        const bool mine = L->unfinished.empty();
        const auto& tiles = mine ? L->yours_tiles : L->engine_tiles;
        if (tiles.empty()) return st;
        size_t pick = 0;
        if (picked.x >= 0 && L->n > 0) {
            const int x = int(picked.x) * L->n / std::max(shown_n, 1),
                      y = int(picked.y) * L->n / std::max(shown_n, 1);
            for (size_t i = 0; i < tiles.size(); ++i)
                if (x >= tiles[i].x0 && x < tiles[i].x1 && y >= tiles[i].y0 && y < tiles[i].y1)
                    pick = i;
        } else {
            for (size_t i = 0; i < tiles.size(); ++i)
                if (tiles[i].length > tiles[pick].length) pick = i;
        }
        const TileInfo& t = tiles[pick];
        const int kk = 1 << L->depth;
        st.values.push_back({"tile", "(" + std::to_string(int(pick) % kk) + ", " +
                                         std::to_string(int(pick) / kk) + ") of " +
                                         std::to_string(kk) + " x " + std::to_string(kk) +
                                         (picked.x >= 0 ? "" : ", the longest")});
        st.values.push_back({"range", interval_text(t.range)});
        st.values.push_back({"primitives", std::to_string(t.primitives) + " kept, " +
                                               std::to_string(L->full_primitives - t.primitives) +
                                               " pruned"});
        st.values.push_back(
            {"length", std::to_string(t.length) + " of " + std::to_string(L->full_length)});
        st.line = line_for(t.range.lo > 0 || t.range.hi < 0, t.length < L->full_length);
        if (mine && L->engine_tiles[pick].length != t.length)
            st.values.push_back(
                {"engine", std::to_string(L->engine_tiles[pick].length) + " (differs)"});
        st.code_title = mine ? "pruning, per tile (your rules)" : "pruning, per tile (engine)";
        return st;
    };
    lab.seek = [&](int n) { s.depth = std::clamp(n, 0, deepest); };

    // The layout of the tile views: the main panel as large as fits, the field beside it at
    // under half its size (the same zoom and pan), a colorbar right of the main one.
    auto layout = [&](const Stage& st, bool bar) {
        const Theme& t = st.theme;
        const float pad = float(t.body() * 0.7), top = float(t.body() * 1.7),
                    bottom = float(t.small() * 3.4), bar_w = bar ? float(135 * t.scale) : 0.0f;
        const float side = std::max(
            16.0f, std::min((st.size.x - 3 * pad - bar_w) / 1.45f, st.size.y - top - bottom));
        const float field = std::min(0.45f * side, st.size.x - 3 * pad - bar_w - side);
        const float x0 = st.at.x + 0.5f * (st.size.x - (field + side + pad + bar_w));
        boxes[0] = {vec2(x0, st.at.y + top), vec2(std::max(field, 16.0f))};
        boxes[1] = {vec2(x0 + field + pad, st.at.y + top), vec2(side)};
    };

    // The two panels of a level: the field at the left; at the right the tiles' program
    // lengths, the engine's, yours (Y) or the difference (D), with its colour bar. `unfinished`
    // names the tasks still stubbed (then only the engine's is shown, and says why).
    struct TileImages {
        const Image &field, &engine, &yours, &difference;
        std::string unfinished, yours_note;
        long disagree;
        int most_disagree, full_length;
    };
    auto draw_panels = [&](Canvas& c, const Stage& st, const std::string& left,
                           const TileImages& tiles) {
        const Theme& t = st.theme;
        const bool mine = tiles.unfinished.empty();
        const Image* main = &tiles.engine;
        std::string whose = "reference (engine): program length", scale_title = "length";
        ColorScale scale = lab06::length_scale(tiles.full_length);
        if (st.compare == Compare::yours && mine) {
            main = &tiles.yours, whose = "yours" + tiles.yours_note + ": program length";
        } else if (st.compare == Compare::yours) {
            whose = "engine — " + tiles.unfinished + " not done yet";
        } else if (st.compare == Compare::difference && mine) {
            main = &tiles.difference,
            whose = "difference: " + std::to_string(tiles.disagree) + " tiles disagree";
            scale = {0.0f, float(std::max(tiles.most_disagree, 1)), Colormap::magma, false};
            scale_title = "|Δ length|";
        } else if (st.compare == Compare::difference) {
            whose = "engine — " + tiles.unfinished + " not done yet: no difference to show";
        }
        panel_title(c, boxes[0], left, t);
        panel_title(c, boxes[1], whose, t);
        draw_zoomed(c, tiles.field, boxes[0], zoom);
        draw_zoomed(c, *main, boxes[1], zoom);
        themed_colorbar(
            c, boxes[1].at + vec2(boxes[1].size.x + float(16 * t.scale), float(24 * t.scale)),
            vec2(float(22 * t.scale), boxes[1].size.y - float(60 * t.scale)), scale, scale_title, 5,
            t);
    };

    auto draw_slice = [&](Canvas& c, const Stage& st) -> std::string {
        const Theme& t = st.theme;
        const Scene scene = s.scene;
        const SlicePlane plane = s.plane;
        const int depth = std::min(s.depth, deepest);
        char key[160];
        std::snprintf(key, sizeof key, "%s|%.4f|%d", scene.name.c_str(), double(plane.origin.y),
                      depth);
        const int passes = progressive_passes(kSamples, kSamples);
        level_job.want(key, {"pruning the tiles", "lab06.t1 lab06.t2 lab06.t3"}, passes,
                       [scene, plane, depth, passes, cache = references](int pass) {
                           return make_level(scene, plane, depth,
                                             kSamples / progressive_divisor(pass, passes), *cache);
                       });
        const auto L = level_job.latest();
        layout(st, true);
        if (!L) {
            draw_waiting(c, boxes[0].at, boxes[0].size, "pruning the tiles…", t);
            return "level " + std::to_string(depth);
        }
        shown_n = L->n;
        const bool mine = L->unfinished.empty();
        char y[32];
        std::snprintf(y, sizeof y, "%.3g", double(L->plane.origin.y));
        draw_panels(c, st, scene.name + ", y = " + y,
                    {L->field, L->engine, L->yours, L->difference, L->unfinished,
                     L->who.empty() ? std::string() : " (" + L->who + ")", L->disagree,
                     L->most_disagree, L->full_length});
        std::vector<std::string> caption{
            "level " + std::to_string(L->depth) + ": " + std::to_string(1 << (2 * L->depth)) +
                (L->depth ? " tiles." : " tile."),
            "Per sample: whole program " + std::to_string(L->full_length) + ", engine " +
                num(L->engine_run.mean_length, "%.1f") +
                (mine ? ", yours " + num(L->yours_run.mean_length, "%.1f") + "." : ".")};
        if (mine)
            caption.push_back(L->yours_run.wrong_pixels
                                  ? "WRONG PRUNES (red): " +
                                        std::to_string(L->yours_run.wrong_pixels) + " samples"
                                  : "Yours: 0 wrong samples");
        if (L->n < kSamples) caption.push_back("(preview at " + std::to_string(L->n) + "^2)");
        caption_lines(c, st, float(t.body() * 0.7), caption);
        return "level " + std::to_string(depth) + "/" + std::to_string(deepest) + "   zoom " +
               num(zoom.zoom, "%.2g") + "x (wheel, drag)   +/- plane" +
               (level_job.finished() && level_job.fresh() ? "" : "   updating…");
    };

    auto draw_prospero = [&](Canvas& c, const Stage& st) -> std::string {
        const Theme& t = st.theme;
        const kit::ExprTape tape = *vm_tape;
        const std::string name = s.scene.name;
        const int passes =
            progressive_passes(lab06::ProsperoView::kSamples, lab06::ProsperoView::kSamples);
        prospero_job.want(o.scene, {"rendering the expression", "lab06.t3"}, passes,
                          [tape, name, passes](int pass) {
                              return lab06::ProsperoView(tape, name,
                                                         lab06::ProsperoView::kSamples /
                                                             progressive_divisor(pass, passes));
                          });
        layout(st, true);
        const auto v = prospero_job.latest();
        const int level = std::min(s.depth, deepest);
        if (!v) {
            draw_waiting(c, boxes[0].at, boxes[0].size, "rendering the expression…", t);
            return "Prospero: level " + std::to_string(level);
        }
        prospero_level.want(std::to_string(v->n) + "|" + std::to_string(level),
                            {"drawing the tiles", ""}, 1,
                            [v, level](int) { return v->level(level); });
        const auto L = prospero_level.latest();
        if (!L) {
            draw_waiting(c, boxes[0].at, boxes[0].size, "drawing the tiles…", t);
            return "Prospero: level " + std::to_string(level);
        }
        shown_n = L->field.width;
        const bool mine = v->student.unfinished.empty();
        draw_panels(c, st, v->name,
                    {L->field, L->engine, L->yours, L->difference, v->student.unfinished,
                     v->student.note, L->disagree, L->most_disagree, int(v->tape.size())});
        std::vector<std::string> caption{"level " + std::to_string(level) + ": " +
                                             std::to_string(L->undecided) + " undecided, " +
                                             std::to_string(L->inside) + " inside, " +
                                             std::to_string(L->outside) + " outside (grey).",
                                         "Whole program " + std::to_string(v->tape.size()) +
                                             ". Left: the text, blue where f < 0."};
        if (mine)
            caption.push_back(v->yours_wrong
                                  ? "WRONG (red): " + std::to_string(v->yours_wrong) + " pixels"
                                  : "Your rule: 0 wrong pixels");
        if (v->n < lab06::ProsperoView::kSamples)
            caption.push_back("(preview at " + std::to_string(v->n) + "^2)");
        caption_lines(c, st, float(t.body() * 0.7), caption);
        return "Prospero: level " + std::to_string(level) + "/" + std::to_string(deepest) +
               "   zoom " + num(zoom.zoom, "%.2g") + "x (wheel, drag)" +
               (prospero_job.finished() && prospero_level.finished() ? "" : "   refining…");
    };

    auto draw_trace = [&](Canvas& c, const Stage& st) -> std::string {
        const Theme& t = st.theme;
        // Shaded large on the left, program length and steps stacked on the right.
        const float pad = float(t.body() * 0.7), top = float(t.body() * 1.7),
                    bottom = float(t.small() * 2.0), bar_w = float(100 * t.scale);
        const float H = st.size.y - top - bottom;
        const float aspect =
            float(s.scene.camera.width) / float(std::max(s.scene.camera.height, 1));
        // The big panel as tall as the two small ones stacked: (W' - sh a) / a = 2 sh + top.
        const float W = st.size.x - 3 * pad - bar_w;
        float small_h = std::max(8.0f, (W / aspect - top) / 3.0f);
        if (2 * small_h + top > H) small_h = std::max(8.0f, 0.5f * (H - top));
        const float small_w = small_h * aspect;
        float big_w = W - small_w, big_h = big_w / aspect;
        if (big_h > H) big_h = H, big_w = H * aspect;
        const Box big{st.at + vec2(pad, top), vec2(big_w, big_h)};
        const Box b1{vec2(big.at.x + big_w + pad, st.at.y + top), vec2(small_w, small_h)};
        const Box b2{vec2(b1.at.x, b1.at.y + small_h + top), vec2(small_w, small_h)};
        const ivec2 px(std::max(8, int(big_w)), std::max(8, int(big_h)));
        const Scene scene = s.scene;
        const int passes = progressive_passes(px.x, px.y);
        trace_job.want(scene.name + "|" + std::to_string(px.x) + "x" + std::to_string(px.y),
                       {"tracing the scene with pruning", ""}, passes,
                       [scene, px, passes](int pass) {
                           const int d = progressive_divisor(pass, passes);
                           return make_trace(scene, px.x / d, px.y / d);
                       });
        const auto p = trace_job.latest();
        std::string who = st.compare == Compare::reference
                              ? "reference (engine)"
                              : "engine — the tracer prunes with the engine's rules only";
        panel_title(c, big, "shaded: " + who, t);
        panel_title(c, b1, "program length", t);
        panel_title(c, b2, "steps", t);
        if (!p) {
            draw_waiting(c, big.at, big.size, "tracing…", t);
            return "3D: tracing";
        }
        c.image(p->shaded, big.at, big.size);
        c.image(p->length, b1.at, b1.size);
        c.image(p->steps, b2.at, b2.size);
        themed_colorbar(c, b1.at + vec2(b1.size.x + float(12 * t.scale), 0.0f),
                        vec2(float(18 * t.scale), b1.size.y), p->length_scale, "nodes", 3, t);
        themed_colorbar(c, b2.at + vec2(b2.size.x + float(12 * t.scale), 0.0f),
                        vec2(float(18 * t.scale), b2.size.y), p->steps_scale, "steps", 3, t);
        c.text(vec2(big.at.x, st.at.y + st.size.y - float(t.small() * 0.6)), p->caption, t.small(),
               t.muted());
        return "3D: the engine's tracer with pruning   scene: " + s.scene.name +
               (trace_job.finished() ? "" : "   refining…");
    };

    lab.draw = [&](Canvas& c, const Stage& st) {
        if (s.trace) return draw_trace(c, st);
        return s.prospero ? draw_prospero(c, st) : draw_slice(c, st);
    };

    lab.inspect = [&](vec2 p) -> std::optional<Inspection> {
        if (s.trace || shown_n <= 0) return std::nullopt;
        for (const Box& b : boxes) {
            if (!b.contains(p)) continue;
            const vec2 u = zoom.to_image(b, shown_n, p);
            const int x = std::clamp(int(u.x), 0, shown_n - 1),
                      y = std::clamp(int(u.y), 0, shown_n - 1);
            picked = vec2(float(x), float(y));
            Inspection in{p, {}};
            if (s.prospero) {
                const auto v = prospero_job.latest();
                if (!v || v->n != shown_n) return std::nullopt;
                const int level = std::min(s.depth, deepest);
                in.lines.push_back("f = " + num(v->reference.field[size_t(y) * v->n + x], "%.4g") +
                                   " at pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                                   ")");
                const auto& tiles = v->student.unfinished.empty() ? v->yours : v->engine;
                if (const kit::Tile2D* t = lab06::ProsperoView::tile_at(tiles, level, x, y))
                    in.lines.push_back(std::string(t->state == kit::Tile2D::ambiguous ? "undecided"
                                                   : t->state == kit::Tile2D::inside  ? "inside"
                                                                                      : "outside") +
                                       " tile of level " + std::to_string(t->level) + ": length " +
                                       std::to_string(t->length));
                return in;
            }
            const auto L = level_job.latest();
            if (!L || L->n != shown_n) return std::nullopt;
            const bool mine = L->unfinished.empty();
            const auto& tiles = mine ? L->yours_tiles : L->engine_tiles;
            const int k = 1 << L->depth;
            const int i = std::min(x * k / L->n, k - 1), j = std::min(y * k / L->n, k - 1);
            const TileInfo& t = tiles[size_t(j) * k + i];
            in.lines.push_back("f = " + num(L->values.at(x, y), "%.4g"));
            in.lines.push_back("tile (" + std::to_string(i) + ", " + std::to_string(j) +
                               "): range " + interval_text(t.range));
            in.lines.push_back("kept " + std::to_string(t.primitives) + " of " +
                               std::to_string(L->full_primitives) + " primitives");
            in.lines.push_back("program " + std::to_string(t.length) + " of " +
                               std::to_string(L->full_length) + (mine ? " (yours)" : " (engine)"));
            if (mine && L->engine_tiles[size_t(j) * k + i].length != t.length)
                in.lines.push_back(
                    "engine: " + std::to_string(L->engine_tiles[size_t(j) * k + i].length) +
                    " (differs)");
            return in;
        }
        return std::nullopt;
    };
    run_window(window_options(kInfo, o), lab);
    return 0;
}

}  // namespace

int main(int argc, char** argv) { return run_lab_main(kInfo, program, argc, argv); }
