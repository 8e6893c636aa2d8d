// The 2D metaball field, its ball sets, sampling on all cores, and the Newton projection that
// measures how far a contour point is from the true iso-line.
#include "kit/metaballs.hpp"

#include "kit/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace kit {

namespace {

// Rows [0, n) split over the cores, each thread a contiguous block.
void parallel_rows(int n, const std::function<void(int, int)>& block) {
    const int threads = std::max(1, std::min(default_threads(), n / 16));
    parallel_for(threads, threads, [&](int t, int) {
        block(int(long(n) * t / threads), int(long(n) * (t + 1) / threads));
    });
}

std::string ball_name(size_t i, const Ball& b) {
    return "ball " + std::to_string(i) + " (centre " + std::to_string(b.c.x) + ", " +
           std::to_string(b.c.y) + ", radius " + std::to_string(b.r) + ")";
}

}  // namespace

void validate_balls(const std::vector<Ball>& balls) {
    for (size_t i = 0; i < balls.size(); ++i) {
        const Ball& b = balls[i];
        if (!std::isfinite(b.r) || b.r < 0)
            throw std::invalid_argument(ball_name(i, b) + ": the radius must be finite and >= 0");
        if (!std::isfinite(b.c.x) || !std::isfinite(b.c.y))
            throw std::invalid_argument(ball_name(i, b) + ": the centre must be finite");
    }
}

double metaball_field(const std::vector<Ball>& balls, dvec2 p) {
    double f = 0;
    for (const Ball& b : balls) {
        double dx = p.x - b.c.x, dy = p.y - b.c.y;
        f += (b.r * b.r) / std::max(dy * dy + dx * dx, metaball_min_d2);
    }
    return f;
}

dvec2 metaball_gradient(const std::vector<Ball>& balls, dvec2 p) {
    dvec2 g(0.0);
    for (const Ball& b : balls) {
        dvec2 d = p - b.c;
        double d2 = glm::dot(d, d);
        if (d2 > metaball_min_d2) g += d * (-2.0 * b.r * b.r / (d2 * d2));
    }
    return g;
}

std::vector<Ball> peers_balls() {
    return {{{0.21530209050774177, 0.5804530685183169}, 0.040498448000967496},
            {{0.6974692326810568, 0.2138366294239722}, 0.04717697195055815},
            {{0.3584836892751976, 0.3735770716669227}, 0.08996607875328377},
            {{0.35121779695477606, 0.6576784018671695}, 0.049387562326452944},
            {{0.6656925970055598, 0.2640463755287512}, 0.09702088131064002},
            {{0.4462081315830218, 0.7445817338493486}, 0.05306644484756966},
            {{0.2661776907239931, 0.5568408036949508}, 0.06235445355515361},
            {{0.7849845564495088, 0.4709620166825368}, 0.07319153339231729}};
}

std::vector<std::string> builtin_ball_set_names() {
    return {"trio", "peers", "pair", "single", "tiny"};
}

std::string builtin_ball_set_description(const std::string& name) {
    if (name == "trio") return "three balls: two merge through a neck, one stands apart";
    if (name == "peers") return "the peer benchmark's 8 balls (two closed curves, length 2.69624)";
    if (name == "pair") return "two equal balls just apart: saddle cells between them";
    if (name == "single") return "one ball: the iso-line is the circle of radius 0.25";
    if (name == "tiny") return "one ball and three smaller than a cell of the default grid";
    return "";
}

std::vector<Ball> builtin_ball_set(const std::string& name) {
    if (name == "trio") return {{{0.32, 0.6}, 0.13}, {{0.57, 0.64}, 0.11}, {{0.7, 0.25}, 0.1}};
    if (name == "peers") return peers_balls();
    if (name == "pair") return {{{0.27, 0.5}, 0.15}, {{0.73, 0.5}, 0.15}};
    if (name == "single") return {{{0.5, 0.5}, 0.25}};
    if (name == "tiny")
        return {
            {{0.4, 0.45}, 0.2}, {{0.8, 0.8}, 0.02}, {{0.83, 0.2}, 0.015}, {{0.15, 0.85}, 0.025}};
    std::string list;
    for (const auto& n : builtin_ball_set_names()) list += (list.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown ball set '" + name + "' (built-in sets: " + list + ")");
}

Grid2 sample_field(const std::function<double(dvec2)>& f, int n, dvec2 lo, dvec2 hi) {
    if (n < 2)
        throw std::invalid_argument("grid size n = " + std::to_string(n) +
                                    ": needs at least 2 corners per axis");
    Grid2 g;
    g.nx = g.ny = n;
    g.values.resize(size_t(n) * n);
    parallel_rows(n, [&](int y0, int y1) {
        for (int iy = y0; iy < y1; ++iy) {
            double y = lo.y + (hi.y - lo.y) * (double(iy) / double(n - 1));
            for (int ix = 0; ix < n; ++ix)
                g.at(ix, iy) = f({lo.x + (hi.x - lo.x) * (double(ix) / double(n - 1)), y});
        }
    });
    return g;
}

Grid2 sample_metaballs(const std::vector<Ball>& balls, int n, dvec2 lo, dvec2 hi) {
    validate_balls(balls);
    return sample_field([&](dvec2 p) { return metaball_field(balls, p); }, n, lo, hi);
}

double bilinear_at(const Grid2& g, dvec2 lo, dvec2 hi, dvec2 p) {
    dvec2 u = (p - lo) / (hi - lo) * dvec2(g.nx - 1, g.ny - 1);
    u = glm::clamp(u, dvec2(0.0), dvec2(g.nx - 1, g.ny - 1));
    int ix = std::min(int(u.x), g.nx - 2), iy = std::min(int(u.y), g.ny - 2);
    double tx = u.x - ix, ty = u.y - iy;
    double a = g.at(ix, iy) + (g.at(ix + 1, iy) - g.at(ix, iy)) * tx;
    double b = g.at(ix, iy + 1) + (g.at(ix + 1, iy + 1) - g.at(ix, iy + 1)) * tx;
    return a + (b - a) * ty;
}

std::function<double(dvec2)> bilinear_field(const Grid2& g, dvec2 lo, dvec2 hi) {
    if (g.nx < 2 || g.ny < 2)
        throw std::invalid_argument("a field grid needs at least 2 x 2 corners, got " +
                                    std::to_string(g.nx) + " x " + std::to_string(g.ny));
    // One copy of the grid, shared by the copies of the function (a std::function is copied
    // freely: the values must not be).
    auto grid = std::make_shared<const Grid2>(g);
    return [grid, lo, hi](dvec2 p) { return bilinear_at(*grid, lo, hi, p); };
}

dvec2 project_to_iso(const std::vector<Ball>& balls, dvec2 p, double iso, double max_step,
                     bool* converged) {
    dvec2 x = p;
    bool ok = false;
    for (int i = 0; i < 64; ++i) {
        double r = metaball_field(balls, x) - iso;
        if (i >= 8 && std::abs(r) < 1e-13 * std::max(1.0, std::abs(iso))) {
            ok = true;
            break;
        }
        dvec2 g = metaball_gradient(balls, x);
        double g2 = glm::dot(g, g);
        if (!(g2 > 0) || !std::isfinite(g2)) break;
        dvec2 step = g * (r / g2);
        double len = glm::length(step);
        if (len > max_step) step *= max_step / len;
        x -= step;
    }
    if (!ok) ok = std::abs(metaball_field(balls, x) - iso) < 1e-9 * std::max(1.0, std::abs(iso));
    if (converged) *converged = ok;
    return x;
}

IsoError iso_distance(const std::vector<Ball>& balls, const std::vector<dvec2>& points, double iso,
                      double max_step) {
    IsoError e;
    double sum = 0;
    for (dvec2 p : points) {
        bool ok = false;
        double d = glm::length(project_to_iso(balls, p, iso, max_step, &ok) - p);
        if (!ok) ++e.not_converged;
        e.max = std::max(e.max, d);
        sum += d;
        ++e.points;
    }
    e.mean = e.points ? sum / double(e.points) : 0;
    return e;
}

}  // namespace kit
