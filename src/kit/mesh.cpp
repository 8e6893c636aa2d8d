// The indexed triangle mesh: checks by sorting edges, PLY/OBJ writers, and a software
// rasterizer (z-buffer, flat shading) for previews without OpenGL.
#include "kit/mesh.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace kit {

namespace {

std::runtime_error file_error(const std::string& path, const std::string& what) {
    return std::runtime_error("cannot write mesh '" + path + "': " + what);
}

std::ofstream open_out(const std::string& path, bool binary) {
    std::filesystem::path p(path);
    if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
    std::ofstream out(path, binary ? std::ios::binary : std::ios::out);
    if (!out) throw file_error(path, "the file cannot be opened");
    return out;
}

unsigned char byte_of(float v) { return (unsigned char)(clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); }

}  // namespace

dvec3 triangle_area_vector(const Mesh& m, size_t t) {
    const auto& tri = m.triangles[t];
    dvec3 a(m.positions[tri[0]]), b(m.positions[tri[1]]), c(m.positions[tri[2]]);
    return glm::cross(b - a, c - a);
}

MeshCheck check_mesh(const Mesh& m) {
    MeshCheck r;
    r.triangles = long(m.triangles.size());
    const size_t nv = m.positions.size();
    for (const auto& t : m.triangles)
        for (auto i : t)
            if (i >= nv) ++r.bad_indices;
    if (r.bad_indices) return r;
    std::vector<bool> used(nv, false);
    // Each edge as (low, high, direction): equal (low, high) keys sort together.
    std::vector<std::uint64_t> keys;
    keys.reserve(3 * m.triangles.size());
    for (size_t t = 0; t < m.triangles.size(); ++t) {
        const auto& tri = m.triangles[t];
        dvec3 n = triangle_area_vector(m, t);
        double a2 = glm::length(n);
        if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] || !(a2 > 0))
            ++r.degenerate_triangles;
        if (std::isfinite(a2)) r.area += 0.5 * a2;
        for (int k = 0; k < 3; ++k) {
            std::uint32_t a = tri[k], b = tri[(k + 1) % 3];
            used[a] = true;
            std::uint64_t lo = std::min(a, b), hi = std::max(a, b);
            keys.push_back((lo << 32 | hi) << 1 | (a < b ? 0u : 1u));
        }
    }
    std::sort(keys.begin(), keys.end());
    for (size_t i = 0; i < keys.size();) {
        size_t j = i;
        int forward = 0;
        while (j < keys.size() && keys[j] >> 1 == keys[i] >> 1) forward += (keys[j] & 1) == 0, ++j;
        const long count = long(j - i);
        ++r.edges;
        if (count == 1) ++r.boundary_edges;
        else if (count > 2) ++r.nonmanifold_edges;
        else if (forward != 1) ++r.misoriented_edges;
        i = j;
    }
    for (size_t v = 0; v < nv; ++v) {
        if (used[v]) ++r.vertices;
        else ++r.unreferenced_vertices;
        if (!all_finite(m.positions[v])) ++r.non_finite_vertices;
    }
    r.euler = r.vertices - r.edges + r.triangles;
    return r;
}

Mesh weld_vertices(const Mesh& soup) {
    struct Hash {
        size_t operator()(const vec3& p) const {
            std::uint32_t b[3];
            std::memcpy(b, &p, sizeof b);
            return (size_t(b[0]) * 73856093u) ^ (size_t(b[1]) * 19349663u) ^
                   (size_t(b[2]) * 83492791u);
        }
    };
    std::unordered_map<vec3, std::uint32_t, Hash> index;
    Mesh out;
    std::vector<std::uint32_t> remap(soup.positions.size());
    for (size_t i = 0; i < soup.positions.size(); ++i) {
        vec3 p = soup.positions[i] + vec3(0.0f);  // -0 and +0 weld
        auto [it, added] = index.emplace(p, std::uint32_t(out.positions.size()));
        if (added) out.positions.push_back(p);
        remap[i] = it->second;
    }
    for (size_t t = 0; t < soup.triangles.size(); ++t) {
        std::array<std::uint32_t, 3> tri{remap[soup.triangles[t][0]], remap[soup.triangles[t][1]],
                                         remap[soup.triangles[t][2]]};
        if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) continue;
        out.triangles.push_back(tri);
        if (!soup.triangle_colours.empty())
            out.triangle_colours.push_back(soup.triangle_colours[t]);
    }
    return out;
}

std::array<vec3, 2> mesh_bounds(const Mesh& m) {
    if (m.positions.empty()) return {vec3(0.0f), vec3(0.0f)};
    vec3 lo(std::numeric_limits<float>::infinity()), hi(-lo);
    for (vec3 p : m.positions)
        if (all_finite(p)) lo = min(lo, p), hi = max(hi, p);
    if (lo.x > hi.x) return {vec3(0.0f), vec3(0.0f)};
    return {lo, hi};
}

void write_ply(const std::string& path, const Mesh& m, bool binary) {
    std::ofstream out = open_out(path, binary);
    const bool colours = m.triangle_colours.size() == m.triangles.size() && !m.triangles.empty();
    out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\n"
        << "comment Implicit Lab mesh\n"
        << "element vertex " << m.positions.size()
        << "\nproperty float x\nproperty float y\nproperty float z\n"
        << "element face " << m.triangles.size() << "\nproperty list uchar int vertex_indices\n";
    if (colours) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    out << "end_header\n";
    if (binary) {  // x86 and ARM are little-endian, as the header says
        out.write(reinterpret_cast<const char*>(m.positions.data()),
                  std::streamsize(m.positions.size() * sizeof(vec3)));
        std::vector<char> face(1 + 12 + 3);
        face[0] = 3;
        for (size_t t = 0; t < m.triangles.size(); ++t) {
            std::int32_t idx[3] = {std::int32_t(m.triangles[t][0]), std::int32_t(m.triangles[t][1]),
                                   std::int32_t(m.triangles[t][2])};
            std::memcpy(&face[1], idx, 12);
            if (colours)
                for (int k = 0; k < 3; ++k) face[13 + k] = char(byte_of(m.triangle_colours[t][k]));
            out.write(face.data(), colours ? 16 : 13);
        }
    } else {
        char buf[96];
        for (vec3 p : m.positions) {
            std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g\n", p.x, p.y, p.z);
            out << buf;
        }
        for (size_t t = 0; t < m.triangles.size(); ++t) {
            out << "3 " << m.triangles[t][0] << ' ' << m.triangles[t][1] << ' '
                << m.triangles[t][2];
            if (colours)
                for (int k = 0; k < 3; ++k) out << ' ' << int(byte_of(m.triangle_colours[t][k]));
            out << '\n';
        }
    }
    if (!out) throw file_error(path, "writing failed (disk full?)");
}

void write_obj(const std::string& path, const Mesh& m) {
    std::ofstream out = open_out(path, false);
    out << "# Implicit Lab mesh: " << m.positions.size() << " vertices, " << m.triangles.size()
        << " triangles\n";
    char buf[96];
    for (vec3 p : m.positions) {
        std::snprintf(buf, sizeof buf, "v %.9g %.9g %.9g\n", p.x, p.y, p.z);
        out << buf;
    }
    for (const auto& t : m.triangles)
        out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
    if (!out) throw file_error(path, "writing failed (disk full?)");
}

Camera camera_for_bounds(std::array<vec3, 2> b, float yaw_deg, float pitch_deg, int width,
                         int height) {
    vec3 centre = 0.5f * (b[0] + b[1]);
    float radius = std::max(0.5f * length(b[1] - b[0]), 1e-6f);
    float yaw = radians(yaw_deg), pitch = radians(pitch_deg);
    vec3 dir(std::cos(pitch) * std::sin(yaw), std::sin(pitch), std::cos(pitch) * std::cos(yaw));
    Camera c;
    c.fov_y_deg = 30.0f;
    c.width = width, c.height = height;
    float fit = radius / std::sin(radians(c.fov_y_deg) * 0.5f) *
                (width < height ? float(height) / float(width) : 1.0f);
    c.eye = centre + dir * fit * 1.05f;
    c.target = centre;
    c.up = std::abs(dir.y) > 0.99f ? vec3(0, 0, -1) : vec3(0, 1, 0);
    return c;
}

Image render_mesh(const Mesh& m, const Camera& cam, const MeshRender& s) {
    const int W = cam.width, H = cam.height;
    Image img(W, H, 3);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) img.set_rgb(x, y, s.background);
    std::vector<float> depth(size_t(W) * H, std::numeric_limits<float>::infinity());
    const mat3 camera_from_world = transpose(cam.world_from_camera());
    const float zpx = 0.5f * float(H) / std::tan(radians(cam.fov_y_deg) * 0.5f);
    const float near = 1e-4f * length(cam.target - cam.eye);
    const bool colours = m.triangle_colours.size() == m.triangles.size();
    auto srgb_to_linear = [](vec3 c) { return glm::pow(c, vec3(2.2f)); };
    auto linear_to_srgb = [](vec3 c) { return glm::pow(clamp(c, 0.0f, 1.0f), vec3(1.0f / 2.2f)); };
    for (size_t t = 0; t < m.triangles.size(); ++t) {
        vec3 q[3];  // camera space, and screen x, y, depth
        vec3 sp[3];
        bool ok = true;
        for (int k = 0; k < 3; ++k) {
            size_t i = m.triangles[t][k];
            if (i >= m.positions.size() || !all_finite(m.positions[i])) {
                ok = false;
                break;
            }
            q[k] = camera_from_world * (m.positions[i] - cam.eye);
            float d = -q[k].z;
            if (d < near) {
                ok = false;
                break;
            }  // behind the camera: previews never clip
            sp[k] = vec3(0.5f * float(W) + zpx * q[k].x / d, 0.5f * float(H) - zpx * q[k].y / d, d);
        }
        if (!ok) continue;
        vec3 n = cross(q[1] - q[0], q[2] - q[0]);
        float len = length(n);
        if (!(len > 0)) continue;
        n /= len;
        vec3 centre = (q[0] + q[1] + q[2]) / 3.0f;
        bool front = dot(n, -centre) > 0;
        vec3 light = s.light_dir == vec3(0.0f) ? normalize(-centre)
                                               : normalize(camera_from_world * s.light_dir);
        float lambert = std::abs(dot(n, light));
        vec3 base = front ? (colours ? m.triangle_colours[t] : s.colour) : s.back_colour;
        vec3 colour = linear_to_srgb(srgb_to_linear(base) * (0.18f + 0.82f * lambert));
        // Edge functions over the bounding box, pixel centres at +0.5.
        float area =
            (sp[1].x - sp[0].x) * (sp[2].y - sp[0].y) - (sp[1].y - sp[0].y) * (sp[2].x - sp[0].x);
        if (area == 0 || !std::isfinite(area)) continue;
        int x0 = std::max(0, int(std::floor(std::min({sp[0].x, sp[1].x, sp[2].x}))));
        int x1 = std::min(W - 1, int(std::ceil(std::max({sp[0].x, sp[1].x, sp[2].x}))));
        int y0 = std::max(0, int(std::floor(std::min({sp[0].y, sp[1].y, sp[2].y}))));
        int y1 = std::min(H - 1, int(std::ceil(std::max({sp[0].y, sp[1].y, sp[2].y}))));
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                float px = float(x) + 0.5f, py = float(y) + 0.5f;
                float w0 =
                    ((sp[1].x - px) * (sp[2].y - py) - (sp[1].y - py) * (sp[2].x - px)) / area;
                float w1 =
                    ((sp[2].x - px) * (sp[0].y - py) - (sp[2].y - py) * (sp[0].x - px)) / area;
                float w2 = 1.0f - w0 - w1;
                if (w0 < 0 || w1 < 0 || w2 < 0) continue;
                // Perspective-correct depth: interpolate 1/d.
                float inv = w0 / sp[0].z + w1 / sp[1].z + w2 / sp[2].z;
                float d = 1.0f / inv;
                float& zb = depth[size_t(y) * W + x];
                if (d >= zb) continue;
                zb = d;
                vec3 c = colour;
                if (s.wireframe && std::min({w0, w1, w2}) < 0.04f) c = vec3(0.15f);
                img.set_rgb(x, y, c);
            }
    }
    return img;
}

}  // namespace kit
