// Lab 05 — marching cubes: the program. One cube stepped corner by corner with your lab05.cpp,
// then the whole field meshed with your functions beside the engine's, shaded, error-coloured,
// checked for watertightness and written as PLY and OBJ.
#include "lab05.hpp"
#include "views.hpp"
#include "report.hpp"

#include "kit/background.hpp"
#include "kit/figure.hpp"
#include "kit/mc_tables.hpp"
#include "kit/measure.hpp"
#include "kit/task.hpp"
#include "kit/window.hpp"

#include <algorithm>
#include <bit>
#include <cairo.h>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

using namespace kit;

namespace {

const LabInfo kInfo{
    "lab05-marching-cubes",
    "Lab 05 — marching cubes",
    "Marches a small grid cube by cube through your labs/05-marching-cubes/lab05.cpp (each\n"
    "cube's corners, case index, crossings, triangles), then meshes a field with your functions\n"
    "beside the engine's:\n"
    "shaded, coloured by distance to the true surface, checked (watertight, Euler), as PLY/OBJ.\n"
    "--scene: metaballs (the peers' 8 balls), a built-in or file SDF scene, or a raw .f32/.f64\n"
    "grid (metaballs3d_N.* files: iso 1 on [0,1]^3; other grids: iso 0, below = inside).",
    "metaballs",
    "out/lab05",
    {"Tab  march / mesh / distance error", "+/-  the grid size (the march's, or the mesh's)",
     "Left, Right  the previous / next cube with triangles (march)",
     "Space, Backspace  one cube of the grid on (the march)", "drag  rotate",
     "R  reset sizes, view and step", "Y, D  yours / the engine's / where they differ"},
    {{"--iso", "V",
      "the iso level to mesh (default: 1 for the peers' metaballs, 0 for any other grid or "
      "scene)"}}};

/// --iso, when given.
std::optional<float> iso_option(const LabOptions& o) {
    if (!o.given("--iso")) return std::nullopt;
    return float(o.number("--iso", 0.0, -1e30, 1e30));
}

enum class View { cube, mesh, error };
const int kSizes[] = {8, 12, 16, 24, 32, 48, 64, 96, 128};

struct State {
    View view = View::cube;
    int case_index = 0b10100011, step = 99, size = 5;  // corners 0, 1, 5 and 7 below: two pieces
    float yaw = 35.0f, pitch = 25.0f;
    ivec2 panel{600, 480};  // a mesh panel of the figures (--size WxH)
};

Canvas figure(const State& s, const lab05::Meshes& m) {
    if (s.view == View::cube) {
        Canvas c(1280, 720);
        c.clear(vec3(1.0f));
        const lab05::Steps steps = lab05::mixed_steps();
        CubeView v = lab05::cube_view(s.case_index, s.step, s.yaw, s.pitch, steps);
        draw_cube_view(c, {0, 0}, {1280, 720}, v);
        if (steps.any_yours) c.text({24, 64}, steps.label, text_size::small, vec3(0.3f));
        char edges[16];
        std::snprintf(edges, sizeof edges, "0x%03x", unsigned(mc::edge_table[s.case_index]));
        c.text({24, 36},
               "case " + std::to_string(s.case_index) + ":  edge_table = " + edges + ",  " +
                   std::to_string(mc::triangle_count(s.case_index)) +
                   " triangles in tri_table   (+/- another case)",
               text_size::body, vec3(0.1f), Canvas::Align::left, true);
        return c;
    }
    const bool error = s.view == View::error;
    const ivec2 size = s.panel;
    Camera cam = camera_for_bounds(mesh_bounds(m.engine), s.yaw, s.pitch, size.x, size.y);
    ColorScale scale{1e-5f, 1e-2f, Colormap::magma, true};
    if (error && m.field.distance &&
        !m.engine.triangles.empty()) {  // two decades below the largest error
        float top = float(mesh_error(m.engine, m.field.distance).centroid_max);
        scale.hi = std::max(top, 1e-7f), scale.lo = scale.hi * 0.01f;
    }
    auto shade = [&](Mesh mesh) {
        if (error && m.field.distance) {
            MeshError e = mesh_error(mesh, m.field.distance);
            mesh.triangle_colours.resize(mesh.triangles.size());
            for (size_t t = 0; t < e.triangle.size(); ++t)
                mesh.triangle_colours[t] =
                    colormap(scale.map, scale.to_unit(std::max(e.triangle[t], 1e-9f)));
        }
        return render_mesh(mesh, cam);
    };
    Panel mine{m.steps.brief.empty() ? "your lab05.cpp" : "your lab05.cpp (" + m.steps.brief + ")",
               {},
               m.unfinished};
    Panel ref{"reference (engine)", shade(m.engine)};
    if (m.unfinished.empty()) mine.image = shade(m.yours);
    if (error && m.field.distance) ref.scale = scale, ref.scale_title = "distance";
    std::string caption =
        lab05::checks("engine", m.engine, false) +
        (m.unfinished.empty() ? "   |   " + lab05::checks("yours", m.yours, m.soup) : "");
    if (error && !m.field.distance) caption = "no true surface known to measure against";
    if (!m.empty.empty()) caption = m.empty;
    const std::vector<Panel> panels{mine, ref};
    Canvas c = draw_panels(panels, size,
                           m.field.name + ", " + std::to_string(m.field.grid.nx) + "^3 points.  " +
                               caption);
    if (!m.empty.empty()) {  // an empty mesh: its panels say so, where the mesh would be
        const std::vector<vec2> at = panel_origins(panels, size);
        for (size_t i = 0; i < panels.size(); ++i)
            if (panels[i].unfinished.empty())
                c.text(at[i] + vec2(size) * 0.5f, "no surface at this iso", text_size::body,
                       vec3(0.35f), Canvas::Align::centre);
    }
    return c;
}

int headless(const LabOptions& o, State s) {
    std::filesystem::create_directories(o.out);
    lab05::Meshes m = lab05::make_meshes(o.scene, kSizes[s.size], iso_option(o));
    if (!m.empty.empty()) std::cout << "lab05: " << m.field.name << ": " << m.empty << "\n";
    if (o.width > 0) s.panel = ivec2(o.width, o.height);
    const std::pair<View, const char*> figures[] = {
        {View::cube, "lab05_cube"}, {View::mesh, "lab05_mesh"}, {View::error, "lab05_error"}};
    for (int i = 0; i < 3; ++i) {
        progress(i + 1, 4, std::string("drawing ") + figures[i].second);
        s.view = figures[i].first;
        figure(s, m).write_png(o.out + "/" + figures[i].second + ".png");
    }
    s.view = View::cube;  // the steps of one cube, for the slides
    const int crossings = std::popcount(unsigned(mc::edge_table[s.case_index]));
    for (auto [k, name] :
         {std::pair<int, const char*>{8, "corners"}, {8 + crossings, "crossings"}}) {
        s.step = k;
        figure(s, m).write_png(o.out + "/lab05_cube_" + name + ".png");
    }
    progress(4, 4, "writing lab05_mesh.ply / .obj");
    write_ply(o.out + "/lab05_mesh.ply", m.engine);
    write_obj(o.out + "/lab05_mesh.obj", m.engine);
    if (m.unfinished.empty()) write_ply(o.out + "/lab05_yours.ply", m.yours);
    std::cout << "lab05: figures and meshes written to " << o.out << "/\n";
    return 0;
}

// --- the window ------------------------------------------------------------------------------
// Three views (Tab): the march, one cube a step over a small grid (the timeline); the mesh and
// the distance error over a finer grid. Everything that runs your code, and every render, is a
// background job; draw shows the latest result.

enum class Win { march, mesh, error };
const char* kWinNames[] = {"march", "mesh", "distance error"};
const int kMarchSizes[] = {6, 8, 10, 12, 16, 24};
constexpr int kMarchDefault = 3;  // 12^3 points: 11^3 = 1331 cubes

/// The march the timeline steps: every cube of a small grid through your steps and the
/// engine's, and where they disagree.
struct March {
    std::string name;
    int n = 0;  ///< points per axis
    vec3 lo{0.0f}, hi{1.0f}, spacing{1.0f};
    float iso = 0.0f;
    bool flip = false;                           ///< inside above iso: triangles turned
    std::vector<lab05::CubeStep> engine, yours;  ///< yours empty: the engine's shown
    std::string who;                             ///< "yours: t1 t3, engine: t2 x1" or ""
    std::string not_yours;                       ///< why yours is the engine's
    std::vector<char> differs;                   ///< per cube: yours differs
    long differing = 0;
    const std::vector<lab05::CubeStep>& shown(Compare c) const {
        return c == Compare::reference || yours.empty() ? engine : yours;
    }
};

bool same_cube(const lab05::CubeStep& a, const lab05::CubeStep& b, float tol) {
    if (a.case_index != b.case_index || a.triangles.size() != b.triangles.size()) return false;
    for (size_t t = 0; t < a.triangles.size(); ++t) {
        const auto &p = a.triangles[t], &q = b.triangles[t];
        if (max_component(abs((p.a + p.b + p.c) - (q.a + q.b + q.c))) > 3 * tol) return false;
    }
    return true;
}

March make_march(const std::string& scene, int n, std::optional<float> iso) {
    March m;
    lab05::Field f = lab05::make_field(scene, n, iso);
    // A raw grid comes at its own size: march every k-th point, about n per axis.
    const int k = std::max(1, (std::max({f.grid.nx, f.grid.ny, f.grid.nz}) - 2) / (n - 1) + 1);
    if (k > 1) {
        kit::Grid3 g;
        g.nx = (f.grid.nx - 1) / k + 1, g.ny = (f.grid.ny - 1) / k + 1,
        g.nz = (f.grid.nz - 1) / k + 1;
        g.values.reserve(size_t(g.nx) * g.ny * g.nz);
        for (int z = 0; z < g.nz; ++z)
            for (int y = 0; y < g.ny; ++y)
                for (int x = 0; x < g.nx; ++x) g.values.push_back(f.grid.at(k * x, k * y, k * z));
        f.grid = std::move(g);
        f.settings.spacing *= float(k);
        f.name += ", every " + std::to_string(k) + "th point";
    }
    m.name = f.name, m.n = std::max({f.grid.nx, f.grid.ny, f.grid.nz});
    m.lo = f.settings.origin, m.spacing = f.settings.spacing;
    m.hi =
        m.lo + m.spacing * vec3(float(f.grid.nx - 1), float(f.grid.ny - 1), float(f.grid.nz - 1));
    m.iso = f.settings.iso, m.flip = f.settings.outside == kit::Outside::below;
    // The engine first, then yours: the "has not returned" banner times yours against it.
    m.engine = kit::engine_part([&] { return lab05::record_march(f, lab05::engine_steps()); });
    const lab05::Steps mine = lab05::mixed_steps();
    if (!mine.any_yours) {
        m.not_yours = "lab05.t1-t3 not done yet";
    } else {
        try {
            m.yours = kit::student_part([&] { return lab05::record_march(f, mine); });
            m.who = mine.brief;
        } catch (const std::exception& e) {  // (kit::Cancelled is no exception: it passes)
            m.not_yours = e.what();
            m.yours.clear();
        }
    }
    m.differs.assign(m.engine.size(), 0);
    if (!m.yours.empty())
        for (size_t i = 0; i < m.engine.size(); ++i)
            m.differing += m.differs[i] =
                !same_cube(m.yours[i], m.engine[i], 1e-3f * max_component(m.spacing));
    return m;
}

/// The triangles of the first k cubes; in the difference view the cubes where yours differs
/// show yours red and the engine's blue, the others grey.
Mesh partial_mesh(const March& m, int k, Compare compare) {
    Mesh mesh;
    const bool diff = compare == Compare::difference && !m.yours.empty();
    auto add = [&](const lab05::Triangle& t, vec3 colour) {
        const auto i = std::uint32_t(mesh.positions.size());
        mesh.positions.insert(mesh.positions.end(), {t.a, t.b, t.c});
        mesh.triangles.push_back(m.flip ? std::array<std::uint32_t, 3>{i, i + 2, i + 1}
                                        : std::array<std::uint32_t, 3>{i, i + 1, i + 2});
        if (diff) mesh.triangle_colours.push_back(colour);
    };
    const auto& cubes = m.shown(compare);
    for (int i = 0; i < k && i < int(cubes.size()); ++i) {
        if (diff && m.differs[size_t(i)]) {
            for (const lab05::Triangle& t : m.yours[size_t(i)].triangles)
                add(t, vec3(0.85f, 0.1f, 0.75f));
            for (const lab05::Triangle& t : m.engine[size_t(i)].triangles)
                add(t, vec3(0.1f, 0.7f, 0.2f));
        } else {
            for (const lab05::Triangle& t : cubes[size_t(i)].triangles) add(t, vec3(0.8f));
        }
    }
    return mesh;
}

/// Where a world point lands in a camera's image (pixels from the top-left).
vec2 project(const Camera& c, vec3 p) {
    const vec3 q = glm::transpose(c.world_from_camera()) * (p - c.eye);
    const float z = 0.5f * float(c.height) / std::tan(glm::radians(c.fov_y_deg) * 0.5f);
    const float d = std::max(-q.z, 1e-6f);
    return {0.5f * float(c.width) + z * q.x / d, 0.5f * float(c.height) - z * q.y / d};
}

/// The meshes of the mesh and error views, made once per input and grid size.
struct MeshSet {
    lab05::Meshes m;
    Mesh engine_error, yours_error;  ///< coloured by distance (when the truth is known)
    ColorScale scale{1e-5f, 1e-2f, Colormap::magma, true};
    std::string engine_checks, yours_checks;
};

MeshSet make_mesh_set(const std::string& scene, int n, std::optional<float> iso) {
    MeshSet s{lab05::make_meshes(scene, n, iso)};
    const lab05::Meshes& m = s.m;
    s.engine_checks = lab05::checks("engine", m.engine, false);
    if (m.unfinished.empty()) s.yours_checks = lab05::checks("yours", m.yours, m.soup);
    if (!m.field.distance) return s;
    if (!m.engine.triangles.empty()) {  // two decades below the largest error
        const float top = float(mesh_error(m.engine, m.field.distance).centroid_max);
        s.scale.hi = std::max(top, 1e-7f), s.scale.lo = s.scale.hi * 0.01f;
    }
    auto colour = [&](Mesh mesh) {
        const MeshError e = mesh_error(mesh, m.field.distance);
        mesh.triangle_colours.resize(mesh.triangles.size());
        for (size_t t = 0; t < e.triangle.size(); ++t)
            mesh.triangle_colours[t] =
                colormap(s.scale.map, s.scale.to_unit(std::max(e.triangle[t], 1e-9f)));
        return mesh;
    };
    s.engine_error = colour(m.engine);
    if (m.unfinished.empty()) s.yours_error = colour(m.yours);
    return s;
}

std::string fixed(double v, int digits = 2) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

int program(const LabOptions& o) {
    State s0;
    if (o.mode == LabOptions::Mode::headless) return headless(o, s0);
    if (o.mode == LabOptions::Mode::report) return lab05::run_report(o);

    struct Win_state {
        Win view = Win::march;
        int step = 0;  // the march: cubes marched so far (0: the empty grid)
        int march_size = kMarchDefault, size = 5;
        float yaw = 35.0f, pitch = 25.0f;
    } s;
    Background<March> march;
    Background<Image> march_picture;
    Background<MeshSet> meshes;
    Background<Image> mesh_picture;
    vec2 drag_from(0.0f);
    // Where the last frame put things (for the inspector): the march picture's box and camera.
    Box march_box;
    std::optional<Camera> march_camera;
    const std::string scene = o.scene;
    const std::optional<float> iso = iso_option(o);

    auto march_key = [&] { return scene + "|" + std::to_string(kMarchSizes[s.march_size]); };
    auto want_march = [&] {
        const int n = kMarchSizes[s.march_size];
        march.want(march_key(), {"recording the march", "lab05.t1 lab05.t2 lab05.t3"}, 1,
                   [scene, n, iso](int) { return make_march(scene, n, iso); });
    };
    // The next (d = +1) or previous cube from the current step that makes triangles.
    auto jump = [&](int d) {
        const auto m = march.latest();
        if (!m || !march.fresh()) return;
        const auto& cubes = m->shown(Compare::yours);
        for (int k = s.step + d; k >= 1 && k <= int(cubes.size()); k += d)
            if (!cubes[size_t(k - 1)].triangles.empty()) {
                s.step = k;
                const auto& c = cubes[size_t(k - 1)];
                notify("cube " + std::to_string(k) + ": case " + std::to_string(c.case_index) +
                       ", " + count_of(long(c.triangles.size()), "triangle"));
                return;
            }
        notify(d > 0 ? "no cube with triangles after this one"
                     : "no cube with triangles before this one");
    };

    Lab lab;
    lab.input = [&](const Input& in) {
        if (in.kind == Input::Kind::key) {
            const bool marching = s.view == Win::march;
            if (in.key == Key::next_mode) {
                s.view = Win((int(s.view) + 1) % 3);
                notify(std::string("view: ") + kWinNames[int(s.view)]);
            } else if (in.key == Key::plus || in.key == Key::minus) {
                const int d = in.key == Key::plus ? 1 : -1;
                int& i = marching ? s.march_size : s.size;
                const int last =
                    marching ? int(std::size(kMarchSizes)) - 1 : int(std::size(kSizes)) - 1;
                const int before = i;
                i = std::clamp(i + d, 0, last);
                const int n = marching ? kMarchSizes[i] : kSizes[i];
                const std::string what = std::string(marching ? "march grid " : "grid ") +
                                         std::to_string(n) + "^3 points";
                if (i == before) notify(what + (d > 0 ? " is the largest" : " is the smallest"));
                else
                    notify(what + (marching ? " (" + std::to_string((n - 1) * (n - 1) * (n - 1)) +
                                                  " cubes)"
                                            : ""));
                if (marching && i != before) s.step = 0;
            } else if (marching && (in.key == Key::right || in.key == Key::left)) {
                jump(in.key == Key::right ? 1 : -1);
            } else if (in.key == Key::reset) {
                const Win v = s.view;
                s = Win_state{};
                s.view = v;
                notify("reset: grid sizes, view angle, step 0");
            } else if (in.key == Key::step || in.key == Key::step_back) {
                notify("this view has no steps: Tab goes back to the march");
            }
        } else if (in.kind == Input::Kind::click) {
            drag_from = in.mouse;
        } else if (in.kind == Input::Kind::drag) {
            s.yaw -= (in.mouse.x - drag_from.x) * 0.4f;
            s.pitch = std::clamp(s.pitch + (in.mouse.y - drag_from.y) * 0.4f, -85.0f, 85.0f);
            drag_from = in.mouse;
        }
    };

    const std::vector<std::string> code = {"for each cube (i,j,k) of the grid:",
                                           "  v[0..7] = f at its 8 corners",
                                           "  case = bits of v[c] < iso     t1",
                                           "  if case is 0 or 255: next cube",
                                           "  edges = edge_table[case]",
                                           "  for each edge e in edges:",
                                           "    p[e] = interpolate v on e   t2",
                                           "  tris = tri_table[case]        t3",
                                           "  add tris to the mesh"};

    lab.steps = [&]() -> Steps {
        if (s.view != Win::march) return {};
        Steps st;
        st.unit = "one cube of the grid: its corners, case, crossings and triangles";
        const auto m = march.latest();
        if (!m || !march.fresh()) {
            st.pending = "recording the march…";
            return st;
        }
        st.count = int(m->engine.size());
        st.at = std::min(s.step, st.count);
        st.code = code;
        st.code_title =
            m->yours.empty()
                ? "marching cubes (engine)"
                : "marching cubes (" + (m->who.empty() ? std::string("yours") : m->who) + ")";
        if (st.at == 0) {
            st.description =
                "Step 0: the empty grid of " + std::to_string(m->n) + "^3 points. " +
                "Each step marches one cube; Right jumps to the next cube with triangles.";
            return st;
        }
        const auto& cubes = m->shown(Compare::yours);  // yours; the engine's row when they differ
        const lab05::CubeStep& c = cubes[size_t(st.at - 1)];
        const int ci = c.case_index;
        st.line = ci <= 0 || ci == 255 ? 3 : 8;
        char buf[96];
        std::snprintf(buf, sizeof buf, "(%d, %d, %d)", c.cell.x, c.cell.y, c.cell.z);
        st.values.push_back({"cube", buf});
        for (int h = 0; h < 2; ++h) {
            std::string v;
            for (int i = 4 * h; i < 4 * h + 4; ++i)
                v += (i > 4 * h ? " " : "") + fixed(c.values[size_t(i)]);
            st.values.push_back({h ? "v[4..7]" : "v[0..3]", v});
        }
        std::string bits;
        for (int i = 7; i >= 0; --i) bits += ci < 0 ? '?' : char('0' + (ci >> i & 1));
        st.values.push_back(
            {"case", ci < 0 ? "none (a NaN corner)" : std::to_string(ci) + " = " + bits + "b"});
        std::string edges;
        if (ci > 0 && ci < 255)
            for (int e = 0; e < 12; ++e)
                if (kit::mc::edge_table[size_t(ci)] >> e & 1)
                    edges += (edges.empty() ? "" : " ") + std::to_string(e);
        st.values.push_back({"edges", edges.empty() ? "none" : edges});
        long so_far = 0;
        for (int i = 0; i < st.at; ++i) so_far += long(cubes[size_t(i)].triangles.size());
        st.values.push_back({"tris", std::to_string(c.triangles.size()) + " (" +
                                         std::to_string(so_far) + " so far)"});
        if (!m->yours.empty() && m->differs[size_t(st.at - 1)])
            st.values.push_back(
                {"engine", "case " + std::to_string(m->engine[size_t(st.at - 1)].case_index) +
                               ", " +
                               std::to_string(m->engine[size_t(st.at - 1)].triangles.size()) +
                               " tris: DIFFERS"});
        std::snprintf(buf, sizeof buf, "Cube %d of %d, at (%d, %d, %d): ", st.at, st.count,
                      c.cell.x, c.cell.y, c.cell.z);
        std::string below;
        for (int i = 0; i < 8; ++i)
            if (ci > 0 && (ci >> i & 1)) below += (below.empty() ? "" : ", ") + std::to_string(i);
        if (ci < 0) st.description = buf + std::string("a corner has no value (NaN): skipped.");
        else if (ci == 0)
            st.description = buf + std::string("no corner below iso (case 0): no triangles.");
        else if (ci == 255)
            st.description = buf + std::string("all corners below iso (case 255): no triangles.");
        else
            st.description =
                buf + std::string("corners ") + below + " below iso " + fixed(m->iso, 2) +
                ": case " + std::to_string(ci) + ", " +
                std::to_string(std::popcount(unsigned(kit::mc::edge_table[size_t(ci)]))) +
                " crossings, " + count_of(long(c.triangles.size()), "triangle") + " added.";
        return st;
    };
    lab.seek = [&](int n) { s.step = std::max(0, n); };

    auto draw_march = [&](Canvas& c, const Stage& st) -> std::string {
        const Theme& t = st.theme;
        want_march();
        const auto m = march.latest();
        const float pad = float(t.body() * 0.6), top = float(t.body() * 1.7),
                    bottom = float(t.small() * 3.2);
        const float lw = std::floor(st.size.x * 0.5f);
        const Box left{st.at + vec2(pad, top), vec2(lw - 1.5f * pad, st.size.y - top - bottom)};
        const Box right{st.at + vec2(lw + 0.5f * pad, top),
                        vec2(st.size.x - lw - 1.5f * pad, st.size.y - top - bottom)};
        if (!m) {
            draw_waiting(c, left.at, left.size, "recording the march…", t);
            return "march: recording";
        }
        const int k = std::min(s.step, int(m->engine.size()));
        const Compare cmp = st.compare;
        const ivec2 px(std::max(1, int(left.size.x)), std::max(1, int(left.size.y)));
        const float yaw = s.yaw, pitch = s.pitch;
        char key[160];
        std::snprintf(key, sizeof key, "%s|%d|%d|%.2f|%.2f|%dx%d", march_key().c_str(), int(cmp), k,
                      double(yaw), double(pitch), px.x, px.y);
        march_picture.want(
            key, {"drawing the mesh so far", ""}, 1, [m, k, cmp, yaw, pitch, px](int) {
                const Camera cam = camera_for_bounds({m->lo, m->hi}, yaw, pitch, px.x, px.y);
                MeshRender r;
                r.wireframe = m->n <= 16;
                return render_mesh(partial_mesh(*m, k, cmp), cam, r);
            });
        const bool yours_shown = cmp != Compare::reference && !m->yours.empty();
        std::string whose =
            cmp == Compare::reference ? "reference (engine)"
            : m->yours.empty()        ? "engine — " + m->not_yours
            : cmp == Compare::difference
                ? "yours - engine: " + count_of(m->differing, "cube") + " differ"
                : "yours" + (m->who.empty() ? std::string("") : " (" + m->who + ")");
        panel_title(c, left, whose + (k ? ": cubes 1.." + std::to_string(k) : ": no cube yet"), t);
        if (auto img = march_picture.latest()) c.image(*img, left.at, left.size);
        else draw_waiting(c, left.at, left.size, "drawing…", t);
        // The grid's box and the current cube, over the picture.
        march_box = left;
        march_camera = camera_for_bounds({m->lo, m->hi}, yaw, pitch, px.x, px.y);
        auto edges = [&](vec3 a, vec3 b, vec3 colour, double width) {
            for (int e = 0; e < 12; ++e) {
                const ivec3 p = kit::mc::corner_offset[size_t(kit::mc::edge_corners[size_t(e)][0])],
                            q = kit::mc::corner_offset[size_t(kit::mc::edge_corners[size_t(e)][1])];
                const vec3 wp = a + (b - a) * vec3(p), wq = a + (b - a) * vec3(q);
                c.line(left.at + project(*march_camera, wp) * left.size / vec2(px),
                       left.at + project(*march_camera, wq) * left.size / vec2(px), colour, width);
            }
        };
        edges(m->lo, m->hi, t.muted(), t.line() * 0.5);
        const auto& cubes = m->shown(cmp);
        if (k > 0) {
            const auto& cube = cubes[size_t(k - 1)];
            const vec3 a = m->lo + m->spacing * vec3(cube.cell);
            edges(a, a + m->spacing, t.accent(), t.line() * 1.5);
            // The cube enlarged, at the window's scale.
            CubeView v;
            v.values = cube.values, v.iso = m->iso, v.case_index = cube.case_index;
            for (int e = 0; e < 12; ++e)
                v.crossing[size_t(e)] = (cube.crossing[size_t(e)] - a) / m->spacing;
            for (const lab05::Triangle& tr : cube.triangles)
                v.triangles.push_back(
                    {(tr.a - a) / m->spacing, (tr.b - a) / m->spacing, (tr.c - a) / m->spacing});
            if (cube.case_index < 0) v.case_index = -1, v.unfinished = "a NaN corner: skipped";
            v.yaw_deg = yaw, v.pitch_deg = pitch;
            v.step = cube_view_steps(v);
            panel_title(c, right,
                        std::string(yours_shown ? "your" : "the engine's") + " cube " +
                            std::to_string(k) + ", case " + std::to_string(cube.case_index),
                        t);
            // The kit's cube view, at the window's scale; its own bottom lines (the case and
            // the counts, in the code panel here) fall below the clip, the legend is ours.
            const float sc = float(t.scale), legend = float(t.small() * 2.9);
            if (t.high_contrast)  // the kit's cube view draws dark ink: give it white paper
                c.fill_rect(right.at, right.size - vec2(0.0f, legend), vec3(1.0f), 1.0);
            cairo_save(c.cr());
            cairo_rectangle(c.cr(), right.at.x, right.at.y, right.size.x, right.size.y - legend);
            cairo_clip(c.cr());
            cairo_translate(c.cr(), right.at.x, right.at.y);
            cairo_scale(c.cr(), sc, sc);
            const vec2 size = right.size / sc;
            draw_cube_view(c, vec2(0.0f), vec2(size.x * 0.85f, size.y - legend / sc + 60.0f), v);
            cairo_restore(c.cr());
            c.text(right.at + vec2(0.0f, right.size.y - float(t.small() * 1.6)),
                   "filled corner: below iso (bit set)", t.small(), t.muted());
            const std::string legend_2 = "red: crossings; orange: front, blue: back";
            c.text(right.at + vec2(0.0f, right.size.y - float(t.small() * 0.3)), legend_2,
                   c.fit_size(legend_2, t.small(), 18 * t.scale, right.size.x), t.muted());
        } else {
            draw_waiting(c, right.at, right.size, "step 0: the empty grid", t);
        }
        std::vector<std::string> caption{m->name + ", " + std::to_string(m->n) + "^3 points, iso " +
                                         fixed(m->iso, 2)};
        if (cmp == Compare::difference && !m->yours.empty())
            caption.push_back("magenta: your cubes, green: the engine's");
        if (!m->yours.empty())
            caption.push_back(m->differing ? std::to_string(m->differing) +
                                                 " of your cubes differ from the engine's (D)"
                                           : "every cube of yours matches the engine's");
        caption_lines(c, st, pad, caption);
        return std::string("march: ") + std::to_string(m->n) +
               "^3 points   +/- grid   Left/Right: cubes with triangles" +
               (march_picture.finished() ? "" : "   updating…");
    };

    auto draw_mesh = [&](Canvas& c, const Stage& st) -> std::string {
        const Theme& t = st.theme;
        const int n = kSizes[s.size];
        const std::string mkey = scene + "|" + std::to_string(n);
        meshes.want(mkey, {"meshing the field", "lab05.t1 lab05.t2 lab05.t3 lab05.x1"}, 1,
                    [scene, n, iso](int) { return make_mesh_set(scene, n, iso); });
        const auto ms = meshes.latest();
        const float pad = float(t.body() * 0.6), top = float(t.body() * 1.7),
                    bottom = float(t.small() * 3.2);
        const bool error = s.view == Win::error;
        const bool bar = error || st.compare == Compare::difference;
        const float bar_w = bar ? float(145 * t.scale) : 0.0f;
        const Box box{st.at + vec2(pad, top),
                      vec2(st.size.x - 2 * pad - bar_w, st.size.y - top - bottom)};
        if (!ms) {
            draw_waiting(c, box.at, box.size, "meshing the field…", t);
            return std::string("view: ") + kWinNames[int(s.view)] + "   grid " + std::to_string(n) +
                   "^3";
        }
        const Compare cmp = st.compare;
        const ivec2 px(std::max(1, int(box.size.x)), std::max(1, int(box.size.y)));
        const float yaw = s.yaw, pitch = s.pitch;
        char key[200];
        std::snprintf(key, sizeof key, "%s|%s|%d|%d|%.2f|%.2f|%dx%d", mkey.c_str(),
                      meshes.fresh() ? "fresh" : "old", int(s.view), int(cmp), double(yaw),
                      double(pitch), px.x, px.y);
        const int passes = progressive_passes(px.x, px.y);
        mesh_picture.want(
            std::string(key) + "|" + ms->m.field.name + std::to_string(ms->m.field.grid.nx),
            {"rendering the meshes", ""}, passes,
            [ms, error, cmp, yaw, pitch, px, passes](int pass) {
                const int d = progressive_divisor(pass, passes);
                const Camera cam = camera_for_bounds(mesh_bounds(ms->m.engine), yaw, pitch,
                                                     std::max(1, px.x / d), std::max(1, px.y / d));
                const bool have_error = error && ms->m.field.distance;
                const Mesh& engine = have_error ? ms->engine_error : ms->m.engine;
                const bool mine = ms->m.unfinished.empty();
                const Mesh& yours = !mine ? engine : have_error ? ms->yours_error : ms->m.yours;
                if (cmp == Compare::reference || !mine) return render_mesh(engine, cam);
                if (cmp == Compare::yours) return render_mesh(yours, cam);
                return difference_heatmap(render_mesh(yours, cam), render_mesh(engine, cam), 1.0f);
            });
        const bool mine = ms->m.unfinished.empty();
        std::string title =
            cmp == Compare::reference ? "reference (engine)"
            : !mine                   ? "engine — " + ms->m.unfinished + " is not done yet"
            : cmp == Compare::difference
                ? "|yours − reference|, the shaded pictures"
                : "yours" + (ms->m.steps.brief.empty() ? std::string("")
                                                       : " (" + ms->m.steps.brief + ")");
        if (error && cmp != Compare::difference)
            title += ", coloured by distance to the true surface";
        panel_title(c, box, title, t);
        if (auto img = mesh_picture.latest()) c.image(*img, box.at, box.size);
        else draw_waiting(c, box.at, box.size, "rendering…", t);
        if (bar) {
            const ColorScale sc = cmp == Compare::difference
                                      ? ColorScale{0.0f, 1.0f, Colormap::magma, false}
                                      : ms->scale;
            if (cmp == Compare::difference ? mine : bool(ms->m.field.distance))
                themed_colorbar(
                    c, box.at + vec2(box.size.x + float(16 * t.scale), float(30 * t.scale)),
                    vec2(float(22 * t.scale), box.size.y - float(90 * t.scale)), sc,
                    cmp == Compare::difference ? "|Δ colour|" : "distance", 5, t);
        }
        std::string line1 = ms->m.field.name + ", " + std::to_string(ms->m.field.grid.nx) +
                            "^3 points.  " +
                            (ms->m.empty.empty() ? ms->engine_checks : ms->m.empty);
        std::string line2 =
            mine ? ms->yours_checks : "yours: " + ms->m.unfinished + " is not done yet";
        if (error && !ms->m.field.distance)
            line2 = "a raw grid: no true surface to measure against";
        caption_lines(c, st, pad, {line1, line2});
        return std::string("view: ") + kWinNames[int(s.view)] + "   grid " + std::to_string(n) +
               "^3   +/- grid size   drag: rotate" +
               (mesh_picture.finished() && meshes.fresh() ? "" : "   updating…");
    };

    lab.draw = [&](Canvas& c, const Stage& st) {
        return s.view == Win::march ? draw_march(c, st) : draw_mesh(c, st);
    };

    lab.inspect = [&](vec2 p) -> std::optional<Inspection> {
        if (s.view != Win::march || !march_camera || !march_box.contains(p)) return std::nullopt;
        const auto m = march.latest();
        if (!m) return std::nullopt;
        const int k = std::min(s.step, int(m->engine.size()));
        const auto& cubes = m->shown(Compare::yours);
        const vec2 scale =
            march_box.size / vec2(float(march_camera->width), float(march_camera->height));
        int best = -1;
        float best_d = float(40 * (march_box.size.x / 600.0f));
        vec2 at(0.0f);
        for (int i = 0; i < k; ++i) {
            if (cubes[size_t(i)].triangles.empty()) continue;
            const vec3 centre = m->lo + m->spacing * (vec3(cubes[size_t(i)].cell) + vec3(0.5f));
            const vec2 q = march_box.at + project(*march_camera, centre) * scale;
            const float d = length(q - p);
            if (d < best_d) best_d = d, best = i, at = q;
        }
        if (best < 0) return Inspection{p, {"no marched cube with triangles here"}};
        const auto& cube = cubes[size_t(best)];
        char buf[96];
        std::snprintf(buf, sizeof buf, "cube (%d, %d, %d): step %d", cube.cell.x, cube.cell.y,
                      cube.cell.z, best + 1);
        Inspection in{at,
                      {buf, "case " + std::to_string(cube.case_index) + ", " +
                                count_of(long(cube.triangles.size()), "triangle")}};
        if (!m->yours.empty() && m->differs[size_t(best)])
            in.lines.push_back("engine: case " +
                               std::to_string(m->engine[size_t(best)].case_index) + " (differs)");
        return in;
    };
    run_window(window_options(kInfo, o), lab);
    return 0;
}
}  // namespace

int main(int argc, char** argv) { return run_lab_main(kInfo, program, argc, argv); }
