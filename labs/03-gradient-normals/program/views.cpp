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

struct Eval {
    vec3 q;
    float v;
};

struct Run {
    std::string unfinished;
    std::vector<Eval> evals;
    Normal n;
};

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

}  // namespace lab03
