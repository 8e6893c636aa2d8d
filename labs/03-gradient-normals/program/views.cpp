// Lab 03 — the program's figures: the scene traced once by the engine, then the normal of every
// hit estimated by each of your methods and compared with the exact normal (dual numbers);
// and the step view, which records the evaluations your function really makes.
//
// Sections: the traced scene and the images of one method · the step view · the EXR files
#include "views.hpp"

#include "kit/trace_health.hpp"
#include "kit/measure.hpp"
#include "kit/figure.hpp"
#include "kit/slice.hpp"
#include "kit/task.hpp"
#include "kit/trace.hpp"
#include "kit/background.hpp"
#include "kit/parallel.hpp"

#include <cairo.h>

#include <atomic>
#include <cmath>
#include <cstdio>

namespace lab03 {

using namespace kit;

const char* task_of(FdMethod m) {
    return m == FdMethod::central ? "lab03.t1" : m == FdMethod::forward ? "lab03.t2" : "lab03.x1";
}

Normal student_normal(FdMethod m, const Sdf& f, vec3 p, float h) {
    if (m == FdMethod::central) return normal_central(f, p, h);
    if (m == FdMethod::forward) return normal_forward(f, p, h);
    return normal_tetrahedron(f, p, h);
}

const char* view_name(View v) {
    const char* names[] = {"normal map", "shaded", "angular error", "step by step"};
    return names[int(v)];
}

float FigureState::h() const { return std::pow(10.0f, float(h_exponent)); }

namespace {

using kit::fmt;

std::string fmt_vec(vec3 v, const char* f = "%.4f") {
    return "(" + fmt(v.x, f) + ", " + fmt(v.y, f) + ", " + fmt(v.z, f) + ")";
}
std::string h_text(float h) { return "h = 1e" + std::to_string(int(std::lround(std::log10(h)))); }

// --- the traced scene and the images of one method ----------------------------------------------

struct Hits {
    int w = 0, h = 0;
    std::vector<vec3> p;  // hit point per pixel
    std::vector<char> hit;
    std::vector<std::optional<vec3>> exact;  // exact normal (dual numbers)
};

Hits trace_hits(const Program& prog, const Camera& cam) {
    TraceSettings ts;
    ts.shade = false, ts.epsilon = kit::scene_epsilon(cam);  // the normals are this lab's job
    TraceImages t = render(prog, cam, ts);
    Hits hs;
    hs.w = cam.width, hs.h = cam.height;
    size_t n = size_t(hs.w) * size_t(hs.h);
    hs.p.resize(n), hs.hit.resize(n), hs.exact.resize(n);
    parallel_tiles(hs.w, hs.h, 16, 0, [&](int x0, int y0, int x1, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                size_t i = size_t(y) * size_t(hs.w) + size_t(x);
                hs.hit[i] = t.reason.at(x, y) == float(int(StopReason::hit));
                if (!hs.hit[i]) continue;
                hs.p[i] = cam.ray(float(x) + 0.5f, float(y) + 0.5f).at(t.depth.at(x, y));
                hs.exact[i] = exact_normal(prog, hs.p[i]);
            }
    });
    return hs;
}

struct MethodImages {
    std::string unfinished;
    Image normals, shaded, error, data;  // data: RGB normal, error degrees, status (EXR)
};

const ColorScale kErrorScale{1e-4f, 10.0f, Colormap::magma, true};

// The images of one normal source: `estimate` gives the normal at a hit point (or none).
template <class F> MethodImages images_of(const Hits& hs, const Scene& scene, const F& estimate) {
    MethodImages m;
    m.normals = Image(hs.w, hs.h, 3), m.shaded = Image(hs.w, hs.h, 3);
    m.data = Image(hs.w, hs.h, 5);
    Image err(hs.w, hs.h, 1, NAN);
    parallel_tiles(hs.w, hs.h, 16, 0, [&](int x0, int y0, int x1, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                size_t i = size_t(y) * size_t(hs.w) + size_t(x);
                if (!hs.hit[i]) continue;
                Normal n = estimate(hs.p[i]);
                if (!n) {
                    m.normals.set_rgb(x, y, no_value_colour),
                        m.shaded.set_rgb(x, y, no_value_colour);
                    m.data.at(x, y, 4) = 2;
                    continue;
                }
                m.normals.set_rgb(x, y, *n * 0.5f + 0.5f);
                m.shaded.set_rgb(x, y, shade_phong(hs.p[i], *n, scene.camera.eye, scene.light));
                for (int c = 0; c < 3; ++c) m.data.at(x, y, c) = (*n)[c];
                m.data.at(x, y, 4) = 1;
                if (hs.exact[i]) {
                    float e = float(angle_deg(dvec3(*n), dvec3(*hs.exact[i])));
                    err.at(x, y) = std::max(e, 1e-6f);
                    m.data.at(x, y, 3) = e;
                }
            }
    });
    m.error = apply_colormap(err, kErrorScale);
    for (size_t i = 0; i < hs.hit.size(); ++i)
        if (!hs.hit[i]) m.error.set_rgb(int(i % size_t(hs.w)), int(i / size_t(hs.w)), vec3(1.0f));
    return m;
}

MethodImages student_images(const Hits& hs, const Scene& scene, const Program& prog, FdMethod m,
                            float h) {
    Sdf f = prog;
    std::string unfinished =
        unfinished_task([&] { student_normal(m, f, vec3(0.1f, 0.2f, 0.3f), h); });
    if (!unfinished.empty()) return MethodImages{unfinished, {}, {}, {}, {}};
    return images_of(hs, scene, [&](vec3 p) { return student_normal(m, f, p, h); });
}

// Rows of canvases under a title, as one canvas.
Canvas stack(const Canvas& top, const Canvas& bottom, const std::string& title) {
    const Canvas* rows[] = {&top, &bottom};
    int w = std::max(top.width(), bottom.width()), h = 52 + top.height() + bottom.height();
    Canvas c(w, h);
    c.clear(vec3(1.0f));
    c.text({24, 36}, title, text_size::title, vec3(0.1f), Canvas::Align::left, true);
    float y = 52;
    for (const Canvas* r : rows) {
        c.image(r->to_image(), {0, y}, {float(r->width()), float(r->height())});
        y += float(r->height());
    }
    return c;
}

Canvas image_figure(const FigureState& s) {
    Program prog(s.scene.root);
    const Camera& cam = s.scene.camera;
    ivec2 size(cam.width, cam.height);
    Hits hs = trace_hits(prog, cam);
    float h = s.h();
    std::vector<MethodImages> mine;
    for (FdMethod m : kMethods) mine.push_back(student_images(hs, s.scene, prog, m, h));
    auto title = [&](FdMethod m) {
        return std::string("your ") + fd_method_name(m) + " (" + task_of(m) + ")";
    };
    std::vector<Panel> panels;
    if (s.view == View::error) {
        for (size_t i = 0; i < 3; ++i)
            panels.push_back({title(kMethods[i]), mine[i].error, mine[i].unfinished, kErrorScale,
                              "degrees", "none"});
        MethodImages ref = images_of(
            hs, s.scene, [&](vec3 p) { return fd_normal(FdMethod::central, prog, p, h); });
        panels.push_back(
            {"engine central (reference)", ref.error, "", kErrorScale, "degrees", "none"});
    } else {
        MethodImages exact = images_of(hs, s.scene, [&](vec3 p) { return exact_normal(prog, p); });
        bool map = s.view == View::normals;
        panels.push_back({"exact (dual numbers)", map ? exact.normals : exact.shaded});
        for (size_t i = 0; i < 3; ++i)
            panels.push_back(
                {title(kMethods[i]), map ? mine[i].normals : mine[i].shaded, mine[i].unfinished});
    }
    std::string caption =
        s.view == View::error ? "angle between the estimate and the exact normal; grey: no "
                                "direction; edges and seams are where the gradient jumps"
        : s.view == View::normals
            ? "RGB = n / 2 + 1/2 (x red, y green, z blue); grey: no direction"
            : "ambient + diffuse + specular (kit::shade_phong); grey: no direction";
    Canvas top = draw_panels({panels[0], panels[1]}, size);
    Canvas bottom = draw_panels({panels[2], panels[3]}, size, caption);
    return stack(top, bottom,
                 std::string(view_name(s.view)) + " — scene '" + s.scene.name + "', " + h_text(h));
}

// --- the step view -------------------------------------------------------------------------------

template <class F> Run record(const Program& prog, const F& method) {
    Run r;
    Sdf f = [&](vec3 q) {
        float v = prog.eval(q);
        r.evals.push_back({q, v});
        return v;
    };
    try {
        r.n = method(f);
    } catch (const NotImplemented& e) { r.unfinished = e.task(); }
    return r;
}

void draw_run(Canvas& c, vec2 at, vec2 size, const std::string& title, const Run& r,
              const Program& prog, vec3 p, float h, int step, const std::optional<vec3>& exact) {
    std::string count =
        r.unfinished.empty() ? ": " + std::to_string(r.evals.size()) + " evaluations of f" : "";
    c.text({at.x, at.y - 12}, title + count, text_size::body, vec3(0.1f), Canvas::Align::left,
           true);
    if (!r.unfinished.empty()) {
        c.not_implemented(at, size, r.unfinished);
        return;
    }
    // The field around p, 4 h on each side, sampled at the points floats can hold there (so a
    // tiny h shows the float grid); iso-lines every h, the white line is the surface f = 0.
    float half = std::max(4.0f * h, 1e-7f);
    SlicePlane plane;
    plane.origin = p;
    plane.lo = vec2(-half * size.x / size.y, -half), plane.hi = -plane.lo;
    int w = int(size.x) / 2, hgt = int(size.y) / 2;  // half resolution, shown enlarged
    Image field = sample_slice(prog, plane, w, hgt);
    c.image(colour_slice(field, h, plane.pixel_size(w)), at, size);
    auto to_px = [&](vec3 q) {
        dvec3 d = dvec3(q) - dvec3(p);
        return vec2(at.x + float((d.x - plane.lo.x) / (plane.hi.x - plane.lo.x)) * size.x,
                    at.y + float((plane.hi.y - d.y) / (plane.hi.y - plane.lo.y)) * size.y);
    };
    vec2 centre = to_px(p);
    c.disc(centre, 7, vec3(0.1f));
    int shown = std::min(step, int(r.evals.size()));
    float ty = at.y + size.y + 26;
    for (int i = 0; i < shown; ++i) {
        const Eval& e = r.evals[size_t(i)];
        dvec3 d = dvec3(e.q) - dvec3(p);
        vec2 q = to_px(e.q);
        std::string tag = "#" + std::to_string(i + 1);
        if (std::abs(d.z) > 0)
            tag += d.z > 0 ? " +z" : " -z";  // out of the slice: drawn at its x, y
        // Labels point away from p; samples off the slice at p itself go up-left and down-left.
        vec2 out = q - centre;
        bool at_p = glm::length(out) < 4;
        float tw = float(c.text_width(tag, text_size::small));
        vec2 off = at_p ? vec2(-tw - 22, d.z < 0 ? 40.0f : -22.0f)
                        : normalize(out) * 18.0f + vec2(out.x < -1  ? -tw - 6
                                                        : out.x > 1 ? 6.0f
                                                                    : -tw / 2,
                                                        out.y < -1  ? -4.0f
                                                        : out.y > 1 ? 18.0f
                                                                    : 6.0f);
        c.disc(q, 8, vec3(0.85f, 0.1f, 0.1f));
        c.label(q + off, tag, text_size::small);
        dvec3 step_h = d / double(h);
        if (i < 8)
            c.text({at.x, ty + 22.0f * float(i)},
                   tag + "  f(p + h (" + fmt(step_h.x, "%.0f") + ", " + fmt(step_h.y, "%.0f") +
                       ", " + fmt(step_h.z, "%.0f") + ")) = " + fmt(e.v, "%.9g"),
                   text_size::small, vec3(0.1f));
    }
    ty += 22.0f * float(std::min(shown, 8)) + 6;
    if (step <= int(r.evals.size())) {
        c.text({at.x, ty},
               "Space: next evaluation (" + std::to_string(shown) + " of " +
                   std::to_string(r.evals.size()) + ")",
               text_size::small, vec3(0.4f));
        return;
    }
    float len = 0.8f * half;
    if (exact) c.arrow(centre, to_px(p + *exact * len), vec3(0.1f, 0.7f, 0.2f), 4);
    if (r.n) c.arrow(centre, to_px(p + *r.n * len), vec3(0.9f, 0.1f, 0.1f), 3);
    std::string result = r.n ? "n = " + fmt_vec(*r.n, "%.6f")
                             : std::string("no direction (zero or non-finite gradient)");
    c.text({at.x, ty}, result, text_size::small, vec3(0.8f, 0.1f, 0.1f), Canvas::Align::left, true);
    std::string err = "exact n = " + (exact ? fmt_vec(*exact, "%.6f") : std::string("none"));
    if (exact && r.n)
        err += "   error " + fmt(angle_deg(dvec3(*r.n), dvec3(*exact)), "%.3g") + " deg";
    c.text({at.x, ty + 22}, err, text_size::small, vec3(0.1f, 0.5f, 0.15f), Canvas::Align::left,
           true);
}

Canvas step_figure(const FigureState& s) {
    Program prog(s.scene.root);
    std::vector<vec3> points = step_points(s.scene);
    vec3 p = points[size_t(s.point_index) % points.size()];
    float h = s.h();
    Run mine = record(prog, [&](const Sdf& f) { return student_normal(s.method, f, p, h); });
    Run ref = record(prog, [&](const Sdf& f) { return fd_normal(s.method, f, p, h); });
    std::optional<vec3> exact = exact_normal(prog, p);
    Canvas c(1280, 820);
    c.clear(vec3(1.0f));
    c.text({24, 36},
           std::string(fd_method_name(s.method)) + " differences (" + task_of(s.method) +
               ") at p = " + fmt_vec(p, "%.4g") + ", " + h_text(h),
           text_size::title, vec3(0.1f), Canvas::Align::left, true);
    vec2 size(600, 400);
    draw_run(c, {24, 90}, size, std::string("your lab03.cpp"), mine, prog, p, h, s.step, exact);
    draw_run(c, {656, 90}, size, "engine (kit::fd_normal)", ref, prog, p, h, s.step, exact);
    c.text({24, 806},
           "slice z = p.z, 4 h around p; iso-lines every h, white: f = 0. Green: exact normal, "
           "red: the estimate. +/- h by decades, 1/2/3 method, arrows: point",
           text_size::small, vec3(0.3f));
    return c;
}

}  // namespace

std::vector<vec3> step_points(const Scene& scene) {
    Program prog(scene.root);
    // Candidates on the slice z = 0, pulled onto the surface by Newton steps along the gradient.
    std::vector<vec3> seeds = {{-2.0f + 0.866f, 0.5f, 0},  {0.75f, 0.6f, 0}, {0.75f, 0.75f, 0},
                               {3.2f + 0.175f, 0.303f, 0}, {0.5f, 1.0f, 0},  {-1.0f, -1.0f, 0}};
    std::vector<vec3> out;
    for (vec3 q : seeds) {
        for (int i = 0; i < 8; ++i) {
            Dual3 g = gradient(prog, q);
            float gg = dot(g.d, g.d);
            if (!(gg > 0) || !std::isfinite(g.v)) break;
            q -= g.v * g.d / gg;
            q.z = 0;
        }
        if (std::abs(prog.eval(q)) < 1e-4f) out.push_back(q);
    }
    if (out.empty()) out.push_back(vec3(0.0f));
    return out;
}

Canvas draw_figure(const FigureState& s) {
    return s.view == View::steps ? step_figure(s) : image_figure(s);
}

void write_exr_files(const FigureState& s, const std::string& out) {
    Program prog(s.scene.root);
    Hits hs = trace_hits(prog, s.scene.camera);
    float h = s.h();
    auto normals_only = [](const Image& d) {
        Image n(d.width, d.height, 3);
        for (int y = 0; y < d.height; ++y)
            for (int x = 0; x < d.width; ++x)
                for (int c = 0; c < 3; ++c) n.at(x, y, c) = d.at(x, y, c);
        return n;
    };
    auto error_only = [](const Image& d) {
        Image e(d.width, d.height, 2);
        for (int y = 0; y < d.height; ++y)
            for (int x = 0; x < d.width; ++x)
                e.at(x, y, 0) = d.at(x, y, 3), e.at(x, y, 1) = d.at(x, y, 4);
        return e;
    };
    MethodImages exact = images_of(hs, s.scene, [&](vec3 p) { return exact_normal(prog, p); });
    write_image(out + "/lab03_normals_exact.exr", normals_only(exact.data));
    for (FdMethod m : kMethods) {
        MethodImages mi = student_images(hs, s.scene, prog, m, h);
        if (!mi.unfinished.empty()) continue;
        std::string name = fd_method_name(m);
        write_image(out + "/lab03_normals_" + name + ".exr", normals_only(mi.data));
        write_image(out + "/lab03_error_" + name + ".exr", error_only(mi.data));
    }
}

// --- the window ----------------------------------------------------------------------------------

namespace {

const vec3 kEstimate(0.85f, 0.1f, 0.1f), kExact(0.1f, 0.6f, 0.2f), kEngineRing(0.1f, 0.3f, 0.9f);
const vec3 kBeside(0.55f, 0.2f, 0.75f);  // the other method of the step view (squares)

// A normal as short text: "(0.577, 0.577, 0.577)" or "none".
std::string normal_text(const Normal& n) { return n ? fmt_vec(*n, "%.5f") : std::string("none"); }
std::string short_normal(const Normal& n) { return n ? fmt_vec(*n, "%.3f") : std::string("none"); }

// The angle between two normals in degrees, NaN when either has no direction.
float angle_or_nan(const Normal& a, const Normal& b) {
    if (!a || !b) return NAN;
    return std::max(float(angle_deg(dvec3(*a), dvec3(*b))), 1e-6f);
}

// The offset of an evaluation from p in units of h, rounded when it is a whole number.
dvec3 offset_of(const StepData& d, vec3 q) { return (dvec3(q) - dvec3(d.p)) / double(d.h); }
bool near(dvec3 a, dvec3 b) { return glm::length(a - b) < 1e-3; }
std::string offset_text(dvec3 o) {
    if (near(o, dvec3(0.0))) return "p";
    const char* axis[3] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) {
        dvec3 e(0.0);
        e[i] = 1;
        if (near(o, e)) return std::string("p + h e_") + axis[i];
        if (near(o, -e)) return std::string("p - h e_") + axis[i];
    }
    return "p + h (" + fmt(o.x, "%.3g") + ", " + fmt(o.y, "%.3g") + ", " + fmt(o.z, "%.3g") + ")";
}

// The code of each method as the lecture writes it, and the line evaluation `o` is on.
std::vector<std::string> method_code(FdMethod m) {
    if (m == FdMethod::central)
        return {"for i in x, y, z:", "  a = f(p + h e_i)", "  b = f(p - h e_i)",
                "  g_i = a - b",     "n = g / |g|",        "  (none if |g| is 0 or not finite)"};
    if (m == FdMethod::forward)
        return {"f0 = f(p)",      "for i in x, y, z:", "  a = f(p + h e_i)",
                "  g_i = a - f0", "n = g / |g|",       "  (none if |g| is 0 or not finite)"};
    return {"g = (0, 0, 0)",
            "for k in (1,-1,-1), (-1,-1,1),",
            "         (-1,1,-1), (1,1,1):",
            "  v = f(p + h k)",
            "  g = g + k v",
            "n = g / |g|"};
}
int result_line(FdMethod m) { return m == FdMethod::tetrahedron ? 5 : 4; }
int line_of(FdMethod m, dvec3 o) {
    bool axis = false, plus = false;
    for (int i = 0; i < 3; ++i) {
        dvec3 e(0.0);
        e[i] = 1;
        if (near(o, e)) axis = plus = true;
        if (near(o, -e)) axis = true;
    }
    bool corner = std::abs(std::abs(o.x) - 1) < 1e-3 && std::abs(std::abs(o.y) - 1) < 1e-3 &&
                  std::abs(std::abs(o.z) - 1) < 1e-3;
    if (m == FdMethod::central) return axis ? (plus ? 1 : 2) : -1;
    if (m == FdMethod::forward) return near(o, dvec3(0.0)) ? 0 : axis && plus ? 2 : -1;
    return corner ? 3 : -1;
}

// The gradient as the lecture's formula builds it from the first `n` evaluations: "?" for a
// component not known yet.
std::string partial_gradient(const StepData& d, const Run& r, int n) {
    std::array<std::optional<double>, 3> plus, minus;
    std::optional<double> at_p;
    dvec3 sum(0.0);
    bool any_corner = false;
    for (int k = 0; k < n; ++k) {
        dvec3 o = offset_of(d, r.evals[size_t(k)].q);
        double v = r.evals[size_t(k)].v;
        if (near(o, dvec3(0.0))) at_p = v;
        for (int i = 0; i < 3; ++i) {
            dvec3 e(0.0);
            e[i] = 1;
            if (near(o, e)) plus[size_t(i)] = v;
            if (near(o, -e)) minus[size_t(i)] = v;
        }
        if (line_of(FdMethod::tetrahedron, o) == 3) sum += glm::round(o) * v, any_corner = true;
    }
    std::string out = "(";
    for (int i = 0; i < 3; ++i) {
        std::optional<double> g;
        if (d.method == FdMethod::central && plus[size_t(i)] && minus[size_t(i)])
            g = *plus[size_t(i)] - *minus[size_t(i)];
        if (d.method == FdMethod::forward && plus[size_t(i)] && at_p) g = *plus[size_t(i)] - *at_p;
        if (d.method == FdMethod::tetrahedron && any_corner) g = sum[i];
        out += (i ? ", " : "") + (g ? fmt(*g, "%.4g") : std::string("?"));
    }
    return out + ")";
}

std::string method_title(FdMethod m) {
    return std::string(fd_method_name(m)) +
           (m == FdMethod::tetrahedron ? " technique (" : " differences (") + task_of(m) + ")";
}

}  // namespace

const kit::ColorScale& error_scale() { return kErrorScale; }

void method_steps_code(FdMethod m, Steps& s) {
    s.code_title = method_title(m);
    s.code = method_code(m);
}

NormalData compute_normals(const Scene& scene, float h, int w, int height) {
    static std::atomic<long> serials{0};
    Program prog(scene.root);
    Camera cam = scene.camera;
    cam.width = std::max(w, 1), cam.height = std::max(height, 1);
    Hits hs = trace_hits(prog, cam);
    NormalData d;
    d.serial = ++serials, d.w = hs.w, d.h = hs.h, d.step = h;
    d.hit = hs.hit, d.p = hs.p, d.exact = hs.exact;
    Sdf f = prog;
    for (int m = 0; m < 3; ++m) {
        d.unfinished[size_t(m)] =
            unfinished_task([&] { student_normal(kMethods[m], f, vec3(0.1f, 0.2f, 0.3f), h); });
        d.yours[size_t(m)].resize(d.hit.size()), d.engine[size_t(m)].resize(d.hit.size());
    }
    // The engine's normals first, then yours: the "has not returned" banner measures your
    // code against the engine's on the same points (kit::engine_part, kit::student_part).
    auto every_hit = [&](auto&& normal_at) {
        parallel_tiles(d.w, d.h, 16, 0, [&](int x0, int y0, int x1, int y1) {
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x) {
                    size_t i = size_t(y) * size_t(d.w) + size_t(x);
                    if (d.hit[i]) normal_at(i);
                }
        });
    };
    engine_part([&] {
        every_hit([&](size_t i) {
            for (size_t m = 0; m < 3; ++m) d.engine[m][i] = fd_normal(kMethods[m], prog, d.p[i], h);
        });
    });
    student_part([&] {
        every_hit([&](size_t i) {
            for (size_t m = 0; m < 3; ++m)
                d.yours[m][i] = d.unfinished[m].empty() ? student_normal(kMethods[m], f, d.p[i], h)
                                                        : d.engine[m][i];
        });
    });
    return d;
}

ImagePanels make_panels(const NormalData& d, const Scene& scene, View v, Compare c, int stride) {
    const int w = std::max(1, d.w / stride), hgt = std::max(1, d.h / stride);
    ImagePanels out;
    out.serial = d.serial;
    out.heatmap = v == View::error || c == Compare::difference;
    // Per pixel, on all cores: a normal map or shaded picture, or the angle between two
    // normals on the error scale (white where the ray misses).
    auto picture = [&](const std::vector<Normal>& ns, bool shaded) {
        Image img(w, hgt, 3);
        parallel_tiles(w, hgt, 32, 0, [&](int x0, int y0, int x1, int y1) {
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x) {
                    size_t i = size_t(y * stride) * size_t(d.w) + size_t(x * stride);
                    if (!d.hit[i]) continue;
                    const Normal& n = ns[i];
                    img.set_rgb(x, y,
                                !n       ? no_value_colour
                                : shaded ? shade_phong(d.p[i], *n, scene.camera.eye, scene.light)
                                         : *n * 0.5f + 0.5f);
                }
        });
        return img;
    };
    auto heat = [&](const std::vector<Normal>& a, const std::vector<Normal>& b) {
        Image img(w, hgt, 3);
        parallel_tiles(w, hgt, 32, 0, [&](int x0, int y0, int x1, int y1) {
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x) {
                    size_t i = size_t(y * stride) * size_t(d.w) + size_t(x * stride);
                    img.set_rgb(x, y,
                                d.hit[i] ? colormap(kErrorScale.map,
                                                    kErrorScale.to_unit(angle_or_nan(a[i], b[i])))
                                         : vec3(1.0f));
                }
        });
        return img;
    };
    out.image[0] = picture(d.exact, v == View::shaded);
    out.title[0] = "exact (dual numbers)";
    for (size_t m = 0; m < 3; ++m) {
        const std::string name = fd_method_name(kMethods[m]), task = task_of(kMethods[m]);
        const bool done = d.unfinished[m].empty();
        const bool engine = c == Compare::reference || !done;
        const std::vector<Normal>& ns = engine ? d.engine[m] : d.yours[m];
        if (c == Compare::difference) {
            out.image[m + 1] = heat(d.yours[m], d.engine[m]);
            float largest = 0;  // said in the title: black can be 0 or just below the scale
            for (size_t i = 0; i < d.hit.size(); i += size_t(stride))
                if (d.hit[i])
                    if (float a = angle_or_nan(d.yours[m][i], d.engine[m][i]); a > largest)
                        largest = a;
            out.title[m + 1] = !done              ? name + ": " + task + " is not done yet"
                               : largest <= 1e-6f ? name + ": yours = the engine's"
                                                  : name + ": yours vs engine's, up to " +
                                                        fmt(largest, "%.2g") + " deg";
        } else {
            out.image[m + 1] =
                v == View::error ? heat(ns, d.exact) : picture(ns, v == View::shaded);
            out.title[m + 1] = c == Compare::reference ? "engine: " + name + " (kit::fd_normal)"
                               : done                  ? "yours: " + name + " (" + task + ")"
                                                       : "engine — " + task + " is not done yet";
        }
        out.engine[m + 1] = !done;
    }
    for (size_t i = 0; i < 4; ++i) {  // uploaded here, so the window only copies pixels
        out.surface[i] = std::make_shared<Canvas>(w, hgt);
        out.surface[i]->image(out.image[i], vec2(0.0f), vec2(float(w), float(hgt)));
        out.image[i] = Image();
    }
    return out;
}

ImageLayout image_layout(const Stage& st) {
    ImageLayout L;
    const double s = st.theme.scale;
    L.title = st.theme.small();
    // The same pixels in either theme (C must not start a new render): room for the larger.
    const float gap = float(10 * s), title_h = float(18 * 1.15 * s * 1.5), bar_w = float(150 * s);
    const float pw = std::max(8.0f, (st.size.x - bar_w - 3 * gap) / 2);
    const float ph = std::max(8.0f, (st.size.y - 2 * title_h - 3 * gap) / 2);
    // The render's size in steps of 24 pixels, drawn to fill the panel: a theme's taller HUD
    // bar or a small resize does not start a new render.
    L.pixels = glm::max(ivec2(int(pw) / 24 * 24, int(ph) / 24 * 24), ivec2(8));
    for (int i = 0; i < 4; ++i)
        L.panel[size_t(i)] = {st.at + vec2(gap + float(i % 2) * (pw + gap),
                                           gap + title_h + float(i / 2) * (ph + gap + title_h)),
                              vec2(pw, ph)};
    L.bar = {st.at + vec2(2 * gap + 2 * pw + gap * 2, gap + title_h + st.theme.body()),
             vec2(float(24 * s), 2 * ph - 2 * float(st.theme.body()))};
    return L;
}

void draw_images(Canvas& cv, const Stage& st, const ImagePanels& p) {
    ImageLayout L = image_layout(st);
    const vec3 ink = st.theme.ink(), red = st.theme.accent();
    for (size_t i = 0; i < 4; ++i) {
        const Box& b = L.panel[i];
        cv.text(b.at - vec2(0.0f, float(L.title * 0.45)), p.title[i], L.title,
                p.engine[i] ? red : ink, Canvas::Align::left, true);
        if (!p.surface[i]) continue;
        const Canvas& img = *p.surface[i];
        cairo_save(cv.cr());
        cairo_translate(cv.cr(), b.at.x, b.at.y);
        cairo_scale(cv.cr(), b.size.x / img.width(), b.size.y / img.height());
        cairo_set_source_surface(cv.cr(), img.surface(), 0, 0);
        const bool whole =
            std::abs(b.size.x / img.width() - std::round(b.size.x / img.width())) < 1e-3;
        cairo_pattern_set_filter(cairo_get_source(cv.cr()),
                                 whole ? CAIRO_FILTER_NEAREST : CAIRO_FILTER_GOOD);
        cairo_rectangle(cv.cr(), 0, 0, img.width(), img.height());
        cairo_fill(cv.cr());
        cairo_restore(cv.cr());
    }
    if (p.heatmap) {
        if (st.theme.high_contrast)  // the colorbar's labels are dark: give them a light ground
            cv.fill_rect(L.bar.at - vec2(float(8 * st.theme.scale), float(st.theme.body() * 1.4)),
                         vec2(float(L.bar.size.x + 110 * st.theme.scale),
                              L.bar.size.y + float(st.theme.body() * 3.2)),
                         vec3(1.0f));
        cv.colorbar(L.bar.at, L.bar.size, kErrorScale, "degrees", 5, "none");
    } else {  // what the colours of a normal map say
        float y = L.bar.at.y;
        const std::pair<const char*, vec3> keys[] = {{"+x", vec3(1, 0.5f, 0.5f)},
                                                     {"+y", vec3(0.5f, 1, 0.5f)},
                                                     {"+z", vec3(0.5f, 0.5f, 1)},
                                                     {"none", no_value_colour}};
        if (p.title[0].size() && st.size.x > 0)
            for (auto& [name, colour] : keys) {
                cv.fill_rect({L.bar.at.x, y}, vec2(L.bar.size.x), colour);
                cv.text({L.bar.at.x + L.bar.size.x * 1.4f, y + L.bar.size.x * 0.8f}, name,
                        st.theme.small(), ink);
                y += L.bar.size.x * 1.8f;
            }
    }
}

std::optional<Inspection> inspect_images(const Stage& st, const NormalData& d, View v, vec2 q) {
    ImageLayout L = image_layout(st);
    for (size_t k = 0; k < 4; ++k) {
        const Box& b = L.panel[k];
        if (!b.contains(q)) continue;
        int x = std::clamp(int((q.x - b.at.x) / b.size.x * float(d.w)), 0, d.w - 1);
        int y = std::clamp(int((q.y - b.at.y) / b.size.y * float(d.h)), 0, d.h - 1);
        size_t i = size_t(y) * size_t(d.w) + size_t(x);
        Inspection in;
        in.marker =
            b.at + (vec2(float(x), float(y)) + 0.5f) * b.size / vec2(float(d.w), float(d.h));
        in.lines.push_back("pixel (" + std::to_string(x) + ", " + std::to_string(y) + ")");
        if (!d.hit[i]) {
            in.lines.push_back("the ray misses the scene");
            return in;
        }
        in.lines.push_back("exact  " + normal_text(d.exact[i]));
        if (k == 0) return in;
        const size_t m = k - 1;
        const bool done = d.unfinished[m].empty();
        if (done) in.lines.push_back("yours  " + normal_text(d.yours[m][i]));
        else in.lines.push_back(d.unfinished[m] + " not done");
        in.lines.push_back("engine " + normal_text(d.engine[m][i]));
        auto deg = [](float a) {
            return std::isnan(a) ? std::string("-") : fmt(a, "%.3g") + " deg";
        };
        if (done)
            in.lines.push_back("error of yours   " + deg(angle_or_nan(d.yours[m][i], d.exact[i])));
        in.lines.push_back("error of engine's " + deg(angle_or_nan(d.engine[m][i], d.exact[i])));
        if (done)
            in.lines.push_back("yours vs engine's " +
                               deg(angle_or_nan(d.yours[m][i], d.engine[m][i])));
        (void)v;
        return in;
    }
    return std::nullopt;
}

StepData compute_steps(const Scene& scene, int point, FdMethod m, float h, ivec2 px) {
    Program prog(scene.root);
    std::vector<vec3> points = step_points(scene);
    StepData d;
    d.p = points[size_t(point) % points.size()], d.h = h, d.method = m;
    const vec3 p = d.p;
    d.engine = engine_part(
        [&] { return record(prog, [&](const Sdf& f) { return fd_normal(m, f, p, h); }); });
    d.yours = student_part(
        [&] { return record(prog, [&](const Sdf& f) { return student_normal(m, f, p, h); }); });
    d.exact = exact_normal(prog, p);
    const float half = std::max(4.0f * h, 1e-7f);
    px = glm::max(px, ivec2(8));
    d.plane.origin = p;
    d.plane.lo = vec2(-half * float(px.x) / float(px.y), -half), d.plane.hi = -d.plane.lo;
    d.values = sample_slice(prog, d.plane, px.x, px.y);
    d.slice = colour_slice(d.values, h, d.plane.pixel_size(px.x));
    return d;
}

Steps step_state(const StepData& d, int at, Compare c) {
    const Run& r = d.shown(c);
    Steps s;
    s.count = int(r.evals.size());
    s.at = std::clamp(at, 0, s.count);
    s.unit = "one evaluation of f (6 central, 4 others)";
    s.code_title = method_title(d.method);
    s.code = method_code(d.method);
    s.values.push_back({"h", "1e" + std::to_string(int(std::lround(std::log10(d.h))))});
    if (s.at == 0) {
        s.line = 0;
        s.values.push_back({"p", fmt_vec(d.p, "%.4g")});
        s.description = "Before the first evaluation: the normal at p is estimated from " +
                        std::to_string(s.count) + " values of f around it, h apart.";
        return s;
    }
    const Eval& e = r.evals[size_t(s.at - 1)];
    const dvec3 o = offset_of(d, e.q);
    s.line = line_of(d.method, o);
    s.values.push_back({"q", offset_text(o)});
    s.values.push_back({"f(q)", fmt(e.v, "%.7g")});
    s.values.push_back({"g", partial_gradient(d, r, s.at)});
    s.description = "Evaluation " + std::to_string(s.at) + " of " + std::to_string(s.count) +
                    ": f(" + offset_text(o) + ") = " + fmt(e.v, "%.7g") + ".";
    if (s.line < 0)
        s.description += " This is not a point the " + std::string(fd_method_name(d.method)) +
                         " method evaluates.";
    if (s.at == s.count) {
        s.line = result_line(d.method);
        s.values.push_back({"n", normal_text(r.n)});
        s.values.push_back({"exact", normal_text(d.exact)});
        float err = angle_or_nan(r.n, d.exact);
        s.values.push_back({"error", std::isnan(err) ? "-" : fmt(err, "%.3g") + " deg"});
        s.description +=
            r.n ? " The last one: n = g / |g|, " +
                      (std::isnan(err) ? std::string("no exact normal here.")
                                       : fmt(err, "%.3g") + " degrees from the exact normal.")
                : " The last one: g has no direction (zero or not finite).";
    }
    return s;
}

Box step_slice_box(const Stage& st) {
    // The slice takes any shape (its plane follows the box); the table of evaluations beside
    // it needs about 25 characters of code at the small size.
    const float pad = float(12 * st.theme.scale), title = float(st.theme.body() * 1.8);
    const float table_w = std::min(st.size.x * 0.45f, float(st.theme.small() * 0.62 * 27));
    return {st.at + vec2(pad, title),
            glm::max(vec2(st.size.x - table_w - 3 * pad, st.size.y - title - pad), vec2(16.0f))};
}

void draw_steps(Canvas& cv, const Stage& st, const StepData& d, int at) {
    const Compare c = st.compare;
    const Theme& t = st.theme;
    const Run& r = d.shown(c);
    const bool yours_done = d.yours.unfinished.empty();
    const bool both = c == Compare::difference && yours_done;
    const int longest =
        int(std::max(r.evals.size(), d.beside ? d.beside->shown(c).evals.size() : size_t(0)));
    at = std::clamp(at, 0, longest);
    std::string whose = c == Compare::reference ? "engine (kit::fd_normal)"
                        : !yours_done ? "engine — " + d.yours.unfinished + " is not done yet"
                        : both        ? "yours (red), the engine's (blue rings)"
                                      : std::string("yours (") + task_of(d.method) + ")";
    const float pad = float(12 * t.scale);
    const std::string title =
        whose + ": " + fd_method_name(d.method) +
        (d.beside ? std::string(" and ") + fd_method_name(d.beside->method) : std::string()) +
        ", " + h_text(d.h);
    const double room = st.size.x - 2 * pad, wide = cv.text_width(title, t.body(), true);
    cv.text(st.at + vec2(pad, float(t.body() * 1.3)), title,
            wide > room ? std::max(t.small(), t.body() * room / wide) : t.body(),
            !yours_done && c != Compare::reference ? t.accent() : t.ink(), Canvas::Align::left,
            true);
    const Box b = step_slice_box(st);
    cv.image(d.slice, b.at, b.size);
    auto to_px = [&](vec3 q) {
        dvec3 o = dvec3(q) - dvec3(d.p);
        return vec2(b.at.x + float((o.x - d.plane.lo.x) / (d.plane.hi.x - d.plane.lo.x)) * b.size.x,
                    b.at.y +
                        float((d.plane.hi.y - o.y) / (d.plane.hi.y - d.plane.lo.y)) * b.size.y);
    };
    const vec2 centre = to_px(d.p);
    const float r_dot = float(8 * t.scale);
    cv.disc(centre, r_dot * 0.8, vec3(0.1f));
    auto samples = [&](const Run& run, bool rings) {
        for (int i = 0; i < std::min(at, int(run.evals.size())); ++i) {
            const Eval& e = run.evals[size_t(i)];
            vec2 q = to_px(e.q);
            if (rings) cv.circle(q, r_dot * 1.5, kEngineRing, 3 * t.scale);
            else cv.disc(q, r_dot, i + 1 == at ? t.accent() : kEstimate);
            if (rings) continue;
            dvec3 o = offset_of(d, e.q);
            std::string tag = "#" + std::to_string(i + 1) +
                              (std::abs(o.z) > 1e-3 ? (o.z > 0 ? " +z" : " -z") : "");
            vec2 out = q - centre;
            float tw = float(cv.text_width(tag, t.small()));
            vec2 off = glm::length(out) < 4 ? vec2(-tw - 2 * r_dot, o.z < 0 ? 2.5f * r_dot : -r_dot)
                                            : normalize(out) * 2.2f * r_dot +
                                                  vec2(out.x < -1  ? -tw
                                                       : out.x > 1 ? 0.0f
                                                                   : -tw / 2,
                                                       out.y > 1 ? float(t.small()) : 0.0f);
            cv.label(q + off, tag, t.small());
        }
    };
    if (both || c != Compare::difference) samples(r, false);
    if (both) samples(d.engine, true);
    if (d.beside) {  // the other method's evaluations so far: squares, in their own colour
        const Run& other = d.beside->shown(c);
        for (int i = 0; i < std::min(at, int(other.evals.size())); ++i) {
            const vec2 q = to_px(other.evals[size_t(i)].q);
            cv.rect(q - vec2(r_dot * 1.25f), vec2(r_dot * 2.5f), kBeside, 3 * t.scale);
        }
    }
    const float len = 0.8f * (d.plane.hi.y - d.plane.lo.y) / 2;
    if (at >= int(r.evals.size())) {
        if (d.exact) cv.arrow(centre, to_px(d.p + *d.exact * len), kExact, 5 * t.scale);
        if (r.n) cv.arrow(centre, to_px(d.p + *r.n * len), kEstimate, 3.5 * t.scale);
        if (both && d.engine.n)
            cv.arrow(centre, to_px(d.p + *d.engine.n * len), kEngineRing, 2 * t.scale);
    }
    // The table of evaluations beside the slice.
    float x = b.at.x + b.size.x + 2 * pad, y = b.at.y + float(t.small());
    const double fs = t.small(), row = fs * 1.4;
    cv.text({x, y}, "p = " + fmt_vec(d.p, "%.4g"), fs, t.ink(), Canvas::Align::left, true);
    y += float(row * 1.3);
    for (int i = 0; i < int(r.evals.size()); ++i) {
        const Eval& e = r.evals[size_t(i)];
        const bool shown = i < at;
        std::string line = "#" + std::to_string(i + 1) + " " + offset_text(offset_of(d, e.q));
        if (shown) line += ": " + fmt(e.v, "%.6g");
        if (shown && both &&
            (size_t(i) >= d.engine.evals.size() || d.engine.evals[size_t(i)].v != e.v ||
             d.engine.evals[size_t(i)].q != e.q))
            line += " *";  // not the engine's evaluation
        // A line too long for the table (the offsets of a tiny h are not whole numbers) goes
        // on two rows, the value under its point.
        std::vector<std::string> rows{line};
        const double room = st.at.x + st.size.x - x - pad;
        if (const size_t colon = line.find(": ");
            cv.code_width(line, fs) > room && colon != std::string::npos)
            rows = {line.substr(0, colon + 1), "   " + line.substr(colon + 2)};
        if (i + 1 == at)
            cv.fill_rect({x - 4, float(y - fs)},
                         vec2(float(st.at.x + st.size.x - x), float(row * rows.size())), t.accent(),
                         0.25);
        for (const std::string& part : rows) {
            cv.code({x, y}, part, fs, shown ? t.ink() : t.muted());
            y += float(row);
        }
    }
    y += float(row * 0.5);
    auto say = [&](const std::string& text, vec3 colour) {
        cv.text({x, y}, text, fs, colour, Canvas::Align::left, true);
        y += float(row);
    };
    if (at >= int(r.evals.size())) {
        say("n = " + short_normal(r.n), kEstimate);
        say("exact " + short_normal(d.exact), kExact);
        float err = angle_or_nan(r.n, d.exact);
        if (!std::isnan(err)) say("error " + fmt(err, "%.3g") + " degrees", t.ink());
        if (both) {
            say("engine " + short_normal(d.engine.n), kEngineRing);
            float diff = angle_or_nan(r.n, d.engine.n);
            if (!std::isnan(diff)) say("yours vs engine: " + fmt(diff, "%.3g") + " deg", t.ink());
        }
    } else {
        say("End: the normal and its error", t.muted());
    }
    if (d.beside) {  // the other method's normal, once its evaluations are all shown
        const Run& other = d.beside->shown(c);
        const std::string name = fd_method_name(d.beside->method);
        if (at >= int(other.evals.size())) {
            say(name + " (squares):", kBeside);
            say("n = " + short_normal(other.n), kBeside);
            const float err = angle_or_nan(other.n, d.exact);
            if (!std::isnan(err)) say("error " + fmt(err, "%.3g") + " degrees", kBeside);
        } else {
            say(name + ": squares", kBeside);
        }
    }
    y += float(row * 0.5);
    cv.text({x, y}, "white: f = 0, lines every h", fs, t.muted());
    y += float(row);
    cv.text({x, y}, "green exact, red estimate", fs, t.muted());
    if (both) cv.text({x, y + float(row)}, "*: not the engine's sample", fs, t.muted());
}

std::optional<Inspection> inspect_steps(const Stage& st, const StepData& d, int at, vec2 q) {
    const Box b = step_slice_box(st);
    if (!b.contains(q) || d.values.width < 1) return std::nullopt;
    int x =
        std::clamp(int((q.x - b.at.x) / b.size.x * float(d.values.width)), 0, d.values.width - 1);
    int y =
        std::clamp(int((q.y - b.at.y) / b.size.y * float(d.values.height)), 0, d.values.height - 1);
    vec3 w = d.plane.pixel_point(x, y, d.values.width, d.values.height);
    Inspection in;
    in.marker = q;
    in.lines.push_back("x, y = " + fmt(w.x, "%.6g") + ", " + fmt(w.y, "%.6g"));
    in.lines.push_back("f = " + fmt(d.values.at(x, y), "%.6g"));
    const Run& r = d.shown(st.compare);
    auto to_px = [&](vec3 e) {
        dvec3 o = dvec3(e) - dvec3(d.p);
        return vec2(b.at.x + float((o.x - d.plane.lo.x) / (d.plane.hi.x - d.plane.lo.x)) * b.size.x,
                    b.at.y +
                        float((d.plane.hi.y - o.y) / (d.plane.hi.y - d.plane.lo.y)) * b.size.y);
    };
    for (int i = 0; i < std::min(at, int(r.evals.size())); ++i)
        if (glm::length(to_px(r.evals[size_t(i)].q) - q) < 14 * st.theme.scale) {
            in.marker = to_px(r.evals[size_t(i)].q);
            in.lines.push_back("#" + std::to_string(i + 1) + " f(" +
                               offset_text(offset_of(d, r.evals[size_t(i)].q)) +
                               ") = " + fmt(r.evals[size_t(i)].v, "%.7g"));
        }
    return in;
}

}  // namespace lab03
