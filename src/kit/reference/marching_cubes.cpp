// The engine's marching cubes. How the fast mesher works:
//   the grid is cut into z-slabs, meshed on all cores; each slab walks its cell layers with two
//   point layers (A below, B above) holding each point's class (below iso, NaN) and the vertex
//   index of every crossing on the x and y edges of that layer, plus one array for the z edges
//   between them, so each crossing is computed once and shared by the (up to) four cubes around
//   its edge. Rows whose points are all on one side are skipped without looking at cubes.
//   A slab also computes the crossings of the layer on its top, in the same order as the next
//   slab does for its bottom layer; the merge drops the copy and points at the next slab's, so
//   the mesh is the same for any number of threads. Crossings that landed on grid corners are
//   welded at the end (the policy in marching_cubes.hpp).
// Index: per-cube steps · slabs · merge and weld. The 3D fields and mesh_error are
// kit/fields3d.cpp; the single-cube figure kit/cube_figure.cpp.
#include "kit/marching_cubes.hpp"

#include "kit/parallel.hpp"

#include <algorithm>
#include <bit>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace kit {

// ---------------------------------------------------------------------------------------------
// Per-cube steps
// ---------------------------------------------------------------------------------------------

int cube_case(const std::array<float, 8>& v, float iso) {
    int c = 0;
    for (int i = 0; i < 8; ++i)
        if (v[size_t(i)] < iso) c |= 1 << i;
    return c;
}

float crossing_t(float va, float vb, float iso) {
    float t = (iso - va) / (vb - va);
    if (t != t) return 0.5f;  // inf - inf, or va == vb == iso
    return clamp(t, 0.0f, 1.0f);
}

vec3 edge_crossing(vec3 pa, vec3 pb, float va, float vb, float iso) {
    if (va == vb) return 0.5f * (pa + pb);
    return pa + crossing_t(va, vb, iso) * (pb - pa);
}

std::vector<std::array<int, 3>> cube_triangle_edges(int c, Outside outside) {
    if (c < 0 || c > 255)
        throw std::out_of_range("cube_triangle_edges: case " + std::to_string(c) +
                                " is not in 0..255");
    std::vector<std::array<int, 3>> out;
    const mc::TriRow& row = mc::tri_table[size_t(c)];
    for (int i = 0; row[size_t(i)] >= 0; i += 3) {
        // The table's normals point to the corners below iso; outside above means reversing.
        if (outside == Outside::below)
            out.push_back({row[size_t(i)], row[size_t(i + 1)], row[size_t(i + 2)]});
        else out.push_back({row[size_t(i)], row[size_t(i + 2)], row[size_t(i + 1)]});
    }
    return out;
}

// ---------------------------------------------------------------------------------------------
// Slabs
// ---------------------------------------------------------------------------------------------

namespace {

constexpr std::uint8_t kBelow = 1, kNan = 2;
constexpr std::uint32_t kNoVertex = 0xffffffffu;
constexpr std::uint8_t kRowAbove = 0, kRowBelow = 1, kRowMixed = 2;

// Case index from the column codes of a cube's two x positions (see Slab::cells).
struct CaseLut {
    std::uint8_t v[256];
    CaseLut() {
        for (int l = 0; l < 16; ++l)
            for (int r = 0; r < 16; ++r) {
                int c = (l & 1) | (l >> 1 & 1) << 3 | (l >> 2 & 1) << 4 | (l >> 3 & 1) << 7;
                c |= (r & 1) << 1 | (r >> 1 & 1) << 2 | (r >> 2 & 1) << 5 | (r >> 3 & 1) << 6;
                v[l | r << 4] = std::uint8_t(c);
            }
    }
};
const CaseLut kLut;

// Scratch arrays, allocated once per worker and never zero-filled: an entry is only read
// where the classes say it was written.
template <class T> struct Scratch {
    std::unique_ptr<T[]> p;
    size_t n = 0;
    void ensure(size_t size) {
        if (size > n) p.reset(new T[size]), n = size;
    }
    T* data() { return p.get(); }
    const T* data() const { return p.get(); }
    T& operator[](size_t i) { return p[i]; }
    const T& operator[](size_t i) const { return p[i]; }
};

// Per row of a layer: its class, and (Flying Edges' trim) the first and last x where a point's
// class differs from the row's first / last point; outside [xl, xr] the row is constant.
struct Layer {
    Scratch<std::uint8_t> cls, row;
    Scratch<int> xl, xr;
    Scratch<std::int32_t> xe, ye;
    bool has_nan = false;
};

struct Work {  // one worker's scratch
    Layer a, b;
    Scratch<std::int32_t> ze;
    Scratch<std::uint8_t> col, nanc;
};

struct Slab {
    int z0 = 0, z1 = 0;  // cell layers [z0, z1)
    bool last = false;
    std::vector<vec3> pos;
    std::vector<std::array<std::uint32_t, 3>> tris;
    /// (grid corner id, local vertex); the id's top byte: 2 axis + 2 when the edge goes on from
    /// the corner to +axis, 2 axis + 1 when it came from -axis
    std::vector<std::pair<std::uint64_t, std::uint32_t>> corners;
    std::uint32_t bottom_end = 0, top_begin = 0;
    long nan_cubes = 0;
};

struct Mesher {
    const float* v;
    int nx, ny, nz;
    McSettings s;
    dvec3 origin, spacing;

    void classify(Layer& L, int z) const {
        L.has_nan = false;
        for (int iy = 0; iy < ny; ++iy) {
            const float* src = v + (size_t(z) * ny + iy) * nx;
            std::uint8_t* c = L.cls.data() + size_t(iy) * nx;
            std::uint8_t orv = 0, andv = 1;
            const float iso = s.iso;
            int ix = 0;
#ifdef __SSE2__
            // 16 points at a time: compare, pack the lane masks to bytes, keep bits 1 and 2.
            const __m128 viso = _mm_set1_ps(iso);
            const __m128i one = _mm_set1_epi8(1), two = _mm_set1_epi8(2);
            __m128i vor = _mm_setzero_si128(), vand = _mm_set1_epi8(-1);
            for (; ix + 16 <= nx; ix += 16) {
                __m128 x0 = _mm_loadu_ps(src + ix), x1 = _mm_loadu_ps(src + ix + 4);
                __m128 x2 = _mm_loadu_ps(src + ix + 8), x3 = _mm_loadu_ps(src + ix + 12);
                __m128i b =
                    _mm_packs_epi16(_mm_packs_epi32(_mm_castps_si128(_mm_cmplt_ps(x0, viso)),
                                                    _mm_castps_si128(_mm_cmplt_ps(x1, viso))),
                                    _mm_packs_epi32(_mm_castps_si128(_mm_cmplt_ps(x2, viso)),
                                                    _mm_castps_si128(_mm_cmplt_ps(x3, viso))));
                __m128i n =
                    _mm_packs_epi16(_mm_packs_epi32(_mm_castps_si128(_mm_cmpunord_ps(x0, x0)),
                                                    _mm_castps_si128(_mm_cmpunord_ps(x1, x1))),
                                    _mm_packs_epi32(_mm_castps_si128(_mm_cmpunord_ps(x2, x2)),
                                                    _mm_castps_si128(_mm_cmpunord_ps(x3, x3))));
                __m128i k = _mm_or_si128(_mm_and_si128(b, one), _mm_and_si128(n, two));
                _mm_storeu_si128(reinterpret_cast<__m128i*>(c + ix), k);
                vor = _mm_or_si128(vor, k), vand = _mm_and_si128(vand, k);
            }
            alignas(16) std::uint8_t lo[16], la[16];
            _mm_store_si128(reinterpret_cast<__m128i*>(lo), vor);
            _mm_store_si128(reinterpret_cast<__m128i*>(la), vand);
            if (ix > 0)
                for (int i = 0; i < 16; ++i) orv |= lo[i], andv &= la[i];
#endif
            for (; ix < nx; ++ix) {
                float x = src[ix];
                std::uint8_t k = std::uint8_t(x < iso) | std::uint8_t(std::uint8_t(x != x) << 1);
                c[ix] = k;
                orv |= k, andv &= k;
            }
            if (orv & kNan) L.has_nan = true;
            L.row[size_t(iy)] = (orv & kNan) || orv != andv ? kRowMixed
                                : orv & kBelow              ? kRowBelow
                                                            : kRowAbove;
            int xl = 0, xr = nx - 1;
            while (xl < nx && c[xl] == c[0]) ++xl;
            while (xr >= 0 && c[xr] == c[nx - 1]) --xr;
            L.xl[size_t(iy)] = xl, L.xr[size_t(iy)] = xr;
        }
    }

    // A vertex on the edge from grid point (i, j, k) one step along `axis`.
    std::uint32_t vertex(Slab& sl, int i, int j, int k, int axis, float va, float vb) const {
        float t = crossing_t(va, vb, s.iso);
        dvec3 a = origin + spacing * dvec3(i, j, k);
        vec3 p(a);
        double ca = a[axis], cb = a[axis] + spacing[axis];
        p[axis] = float(ca + (cb - ca) * double(t));
        const std::uint32_t id = std::uint32_t(sl.pos.size());
        std::uint64_t corner = std::numeric_limits<std::uint64_t>::max();
        // the corner's id, and in the top byte the way along its edge to the other end
        if (t == 0.0f || p[axis] == float(ca))
            corner = ((std::uint64_t(k) * ny + j) * nx + i) | std::uint64_t(2 * axis + 2) << 56;
        else if (t == 1.0f || p[axis] == float(cb)) {
            ivec3 q(i, j, k);
            q[axis] += 1;
            corner = ((std::uint64_t(q.z) * ny + q.y) * nx + q.x) | std::uint64_t(2 * axis + 1)
                                                                        << 56;
        }
        if (corner != std::numeric_limits<std::uint64_t>::max()) sl.corners.push_back({corner, id});
        sl.pos.push_back(p);
        return id;
    }

    // The points [lo, hi] of a set of rows outside which every row is constant and all agree.
    struct Span {
        int lo, hi;
    };
    template <size_t K>
    Span span(const std::array<const Layer*, K>& layers, const std::array<int, K>& rows) const {
        int lo = nx, hi = -1;
        bool same_first = true, same_last = true;
        const std::uint8_t f0 = layers[0]->cls[size_t(rows[0]) * nx],
                           l0 = layers[0]->cls[size_t(rows[0]) * nx + nx - 1];
        for (size_t k = 0; k < K; ++k) {
            const Layer& L = *layers[k];
            lo = std::min(lo, L.xl[size_t(rows[k])]), hi = std::max(hi, L.xr[size_t(rows[k])]);
            same_first = same_first && L.cls[size_t(rows[k]) * nx] == f0;
            same_last = same_last && L.cls[size_t(rows[k]) * nx + nx - 1] == l0;
        }
        return {same_first ? lo : 0, same_last ? hi : nx - 1};
    }

    static bool crosses(std::uint8_t a, std::uint8_t b) {
        return ((a ^ b) & kBelow) && !((a | b) & kNan);
    }

    void edges_xy(Slab& sl, Layer& L, int z) const {
        const float* layer = v + size_t(z) * ny * nx;
        for (int iy = 0; iy < ny; ++iy) {
            if (L.row[size_t(iy)] != kRowMixed) continue;
            const std::uint8_t* c = L.cls.data() + size_t(iy) * nx;
            const float* f = layer + size_t(iy) * nx;
            const int end = std::min(L.xr[size_t(iy)], nx - 2);
            for (int ix = std::max(L.xl[size_t(iy)] - 1, 0); ix <= end; ++ix)
                if (crosses(c[ix], c[ix + 1]))
                    L.xe[size_t(iy) * nx + ix] =
                        std::int32_t(vertex(sl, ix, iy, z, 0, f[ix], f[ix + 1]));
        }
        for (int iy = 0; iy + 1 < ny; ++iy) {
            if (L.row[size_t(iy)] != kRowMixed && L.row[size_t(iy)] == L.row[size_t(iy + 1)])
                continue;
            const std::uint8_t* c = L.cls.data() + size_t(iy) * nx;
            const float* f = layer + size_t(iy) * nx;
            const Span sp = span<2>({&L, &L}, {iy, iy + 1});
            for (int ix = sp.lo; ix <= sp.hi; ++ix)
                if (crosses(c[ix], c[ix + nx]))
                    L.ye[size_t(iy) * nx + ix] =
                        std::int32_t(vertex(sl, ix, iy, z, 1, f[ix], f[ix + nx]));
        }
    }

    void edges_z(Slab& sl, const Layer& A, const Layer& B, int z, Scratch<std::int32_t>& ze) const {
        const float* fa = v + size_t(z) * ny * nx;
        const float* fb = fa + size_t(ny) * nx;
        for (int iy = 0; iy < ny; ++iy) {
            if (A.row[size_t(iy)] != kRowMixed && A.row[size_t(iy)] == B.row[size_t(iy)]) continue;
            const Span sp = span<2>({&A, &B}, {iy, iy});
            for (int ix = sp.lo; ix <= sp.hi; ++ix) {
                size_t i = size_t(iy) * nx + ix;
                if (crosses(A.cls[i], B.cls[i]))
                    ze[i] = std::int32_t(vertex(sl, ix, iy, z, 2, fa[i], fb[i]));
            }
        }
    }

    void cells(Slab& sl, const Layer& A, const Layer& B, const Scratch<std::int32_t>& ze,
               Scratch<std::uint8_t>& col, Scratch<std::uint8_t>& nanc) const {
        const bool nan = A.has_nan || B.has_nan;
        const bool flip = s.outside == Outside::above;  // the table's normals point below
        const std::int32_t* base[12] = {A.xe.data(), A.ye.data(), A.xe.data(), A.ye.data(),
                                        B.xe.data(), B.ye.data(), B.xe.data(), B.ye.data(),
                                        ze.data(),   ze.data(),   ze.data(),   ze.data()};
        const size_t off[12] = {0, 1, size_t(nx),     0,         0, 1, size_t(nx), 0,
                                0, 1, size_t(nx) + 1, size_t(nx)};
        for (int iy = 0; iy + 1 < ny; ++iy) {
            std::uint8_t r = A.row[size_t(iy)];
            if (r != kRowMixed && A.row[size_t(iy + 1)] == r && B.row[size_t(iy)] == r &&
                B.row[size_t(iy + 1)] == r)
                continue;
            const size_t row0 = size_t(iy) * nx, row1 = row0 + nx;
            const Span sp = span<4>({&A, &A, &B, &B}, {iy, iy + 1, iy, iy + 1});
            const int c0 = std::max(sp.lo - 1, 0), c1 = std::min(sp.hi, nx - 2);  // cubes [c0, c1]
            for (int ix = c0; ix <= c1 + 1; ++ix) {
                std::uint8_t a0 = A.cls[row0 + ix], a1 = A.cls[row1 + ix], b0 = B.cls[row0 + ix],
                             b1 = B.cls[row1 + ix];
                col[size_t(ix)] =
                    std::uint8_t((a0 & 1) | (a1 & 1) << 1 | (b0 & 1) << 2 | (b1 & 1) << 3);
                if (nan) nanc[size_t(ix)] = std::uint8_t((a0 | a1 | b0 | b1) & kNan);
            }
            for (int ix = c0; ix <= c1; ++ix) {
                if (nan && (nanc[size_t(ix)] | nanc[size_t(ix + 1)])) {
                    ++sl.nan_cubes;
                    continue;
                }
                const int c = kLut.v[col[size_t(ix)] | col[size_t(ix + 1)] << 4];
                if (c == 0 || c == 255) continue;
                const mc::TriRow& row = mc::tri_table[size_t(c)];
                const size_t at = row0 + ix;
                for (int k = 0; row[size_t(k)] >= 0; k += 3) {
                    std::uint32_t i0 =
                        std::uint32_t(base[row[size_t(k)]][at + off[row[size_t(k)]]]);
                    std::uint32_t i1 =
                        std::uint32_t(base[row[size_t(k + 1)]][at + off[row[size_t(k + 1)]]]);
                    std::uint32_t i2 =
                        std::uint32_t(base[row[size_t(k + 2)]][at + off[row[size_t(k + 2)]]]);
                    sl.tris.push_back(flip ? std::array<std::uint32_t, 3>{i0, i2, i1}
                                           : std::array<std::uint32_t, 3>{i0, i1, i2});
                }
            }
        }
    }

    void run(Slab& sl, Work& w) const {
        const size_t n = size_t(nx) * ny;
        for (Layer* L : {&w.a, &w.b})
            L->cls.ensure(n), L->row.ensure(size_t(ny)), L->xl.ensure(size_t(ny)),
                L->xr.ensure(size_t(ny)), L->xe.ensure(n), L->ye.ensure(n);
        w.ze.ensure(n), w.col.ensure(size_t(nx)), w.nanc.ensure(size_t(nx));
        Layer* pa = &w.a;
        Layer* pb = &w.b;
        classify(*pa, sl.z0);
        edges_xy(sl, *pa, sl.z0);
        sl.bottom_end = std::uint32_t(sl.pos.size());
        for (int k = sl.z0; k < sl.z1; ++k) {
            classify(*pb, k + 1);
            edges_z(sl, *pa, *pb, k, w.ze);
            if (k + 1 == sl.z1) sl.top_begin = std::uint32_t(sl.pos.size());
            edges_xy(sl, *pb, k + 1);
            cells(sl, *pa, *pb, w.ze, w.col, w.nanc);
            std::swap(pa, pb);
        }
        if (sl.last) sl.top_begin = std::uint32_t(sl.pos.size());
    }
};

// Scratch and slab buffers kept between calls: fresh memory costs a page fault per 4 KB, which
// on a 256^3 grid is as long as the meshing itself.
Recycler<Work>& kept_work() {
    static Recycler<Work> r(64);
    return r;
}
Recycler<Slab>& kept_slabs() {
    static Recycler<Slab> r(256);
    return r;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Merge and weld
// ---------------------------------------------------------------------------------------------

namespace {
/// Vertex sets by union-find, each set named by its smallest vertex (so the mesh does not
/// depend on the order of the unions).
struct Sets {
    std::vector<std::uint32_t> up;
    explicit Sets(size_t n) : up(n) {
        for (size_t i = 0; i < n; ++i) up[i] = std::uint32_t(i);
    }
    std::uint32_t find(std::uint32_t v) {
        while (up[v] != v) v = up[v] = up[up[v]];
        return v;
    }
    void unite(std::uint32_t a, std::uint32_t b) {
        a = find(a), b = find(b);
        if (a != b) up[std::max(a, b)] = std::min(a, b);
    }
};

// Welding, and the plateau rule (marching squares' ridge, in 3D).
// Crossings that landed on the same grid corner are one vertex when the mesh's own edges join
// them (they share a triangle): those edges have length 0 and collapse, with the triangles they
// leave flat. Crossings on one corner from surfaces that only touch there stay apart.
// A layer of grid points exactly at iso between two inside regions (two boxes touching on a
// grid plane) counts as outside, so the cubes on both sides make a sheet on it: a face covered
// twice, wound opposite ways, a zero-width wall. Like the 2D ridge, both sides are dropped and
// the surfaces around them joined at their corners: one surface around both regions.
// Neither may pinch: where the inside touches itself at a corner (or along a face's diagonal of
// corners at iso), one vertex for several crossings can leave an edge of four triangles. Such a
// join is undone: a sheet stays (two coincident sheets, each closed), and crossings joined by
// zero-length edges alone move off the corner by 2^-10 of their edge (no triangle is flat).
class Welder {
public:
    Welder(Mesh& mesh, const std::vector<std::pair<std::uint64_t, std::uint32_t>>& corners, ivec3 n)
        : mesh_(mesh), corners_(corners), n_(n), corner_of_(mesh.positions.size(), kNone),
          way_(mesh.positions.size(), 0), sets_(mesh.positions.size()),
          drop_(mesh.triangles.size(), 0) {
        for (const auto& [id, v] : corners)
            corner_of_[v] = id & kId, way_[v] = std::uint8_t(id >> 56);
        for (std::uint32_t t = 0; t < std::uint32_t(mesh.triangles.size()); ++t) {
            const auto& tri = mesh.triangles[t];
            if (corner_of_[tri[0]] != kNone || corner_of_[tri[1]] != kNone ||
                corner_of_[tri[2]] != kNone)
                touch_.push_back(t);
        }
    }

    void run(dvec3 origin, dvec3 spacing, McStats& st) {
        join_zero_edges();
        // Sets that pinch on their own: their crossings stay apart, off the corner.
        const std::vector<char> pinched = pinches();
        apart_.assign(mesh_.positions.size(), 0);
        for (const auto& c : corners_) apart_[c.second] = pinched[sets_.find(c.second)];
        for (std::uint32_t v = 0; v < std::uint32_t(apart_.size()); ++v)
            if (apart_[v]) sets_.up[v] = v, corner_of_[v] = kNone;
        // The sheets; a sheet whose join pinches is kept, and the others tried again.
        find_sheets();
        const std::vector<std::uint32_t> base = sets_.up;
        std::vector<char> on(sheets_.size(), 1);
        for (int round = 0;; ++round) {
            sets_.up = base;
            for (std::uint32_t t : touch_) drop_[t] = 0;
            for (size_t k = 0; k < sheets_.size(); ++k)
                if (on[k]) apply(sheets_[k]);
            const std::vector<char> p = pinches();
            bool any = false;
            for (size_t k = 0; k < sheets_.size(); ++k)
                if (on[k])
                    for (const auto& [a, b] : sheets_[k].joins)
                        if (p[sets_.find(a)]) on[k] = 0, any = true;
            if (!any) break;
            if (round == 8) std::fill(on.begin(), on.end(), 0);  // not reached in the tests
        }
        for (size_t k = 0; k < sheets_.size(); ++k)
            if (on[k]) st.plateau_triangles += long(sheets_[k].tris.size());
        finish(origin, spacing, st);
    }

private:
    static constexpr std::uint64_t kNone = std::numeric_limits<std::uint64_t>::max();
    static constexpr std::uint64_t kId = (std::uint64_t(1) << 56) - 1;
    struct Sheet {
        std::vector<std::uint32_t> tris;                             // dropped
        std::vector<std::pair<std::uint32_t, std::uint32_t>> joins;  // vertices made one
    };
    Mesh& mesh_;
    const std::vector<std::pair<std::uint64_t, std::uint32_t>>& corners_;
    ivec3 n_;
    std::vector<std::uint64_t> corner_of_;
    std::vector<std::uint8_t> way_;
    Sets sets_;
    std::vector<char> drop_, apart_;
    std::vector<Sheet> sheets_;
    std::vector<std::uint32_t> touch_;  ///< the triangles with a vertex on a corner

    void join_zero_edges() {
        for (std::uint32_t t : touch_)
            for (int k = 0; k < 3; ++k)
                for (int j = k + 1; j < 3; ++j)
                    if (const auto& tri = mesh_.triangles[t];
                        corner_of_[tri[k]] != kNone && corner_of_[tri[k]] == corner_of_[tri[j]])
                        sets_.unite(tri[k], tri[j]);
    }

    /// Per set (by its name): whether its one vertex would have an edge of three or more of the
    /// triangles kept.
    std::vector<char> pinches() {
        const size_t nv = mesh_.positions.size();
        std::vector<std::uint32_t> members(nv, 0);
        for (const auto& c : corners_) ++members[sets_.find(c.second)];
        std::vector<std::pair<std::uint32_t, std::uint32_t>> ends;  // (set, the edge's far end)
        for (std::uint32_t t : touch_) {
            if (drop_[t]) continue;
            std::array<std::uint32_t, 3> m = mesh_.triangles[t];
            bool welded = false;
            for (auto& v : m) {
                const std::uint32_t r = sets_.find(v);
                welded |= r != v || members[r] >= 2;
                v = r;
            }
            if (!welded || m[0] == m[1] || m[1] == m[2] || m[0] == m[2]) continue;  // collapses
            for (int k = 0; k < 3; ++k)
                if (members[m[k]] >= 2)
                    for (int j = 0; j < 3; ++j)
                        if (j != k) ends.push_back({m[k], m[j]});
        }
        std::sort(ends.begin(), ends.end());
        std::vector<char> p(nv, 0);
        for (size_t k = 0; k + 2 < ends.size(); ++k)
            if (ends[k] == ends[k + 2]) p[ends[k].first] = 1;
        return p;
    }

    ivec3 grid_of(std::uint64_t id) const {
        return ivec3(int(id % std::uint64_t(n_.x)),
                     int(id / std::uint64_t(n_.x) % std::uint64_t(n_.y)),
                     int(id / (std::uint64_t(n_.x) * std::uint64_t(n_.y))));
    }

    /// Flat triangles by the grid face they lie in and the way they face: a face covered from
    /// both sides (its quad twice: each side picks its own diagonal), or single triangles on the
    /// same three corners wound opposite ways.
    void find_sheets() {
        struct Key {
            std::uint64_t face;
            std::array<std::uint64_t, 3> c;  ///< its corners, smallest first
            bool up;                         ///< facing +axis
            std::uint32_t t;
        };
        std::vector<Key> keys;
        for (std::uint32_t t : touch_) {
            const auto& tri = mesh_.triangles[t];
            std::array<std::uint64_t, 3> c{corner_of_[tri[0]], corner_of_[tri[1]],
                                           corner_of_[tri[2]]};
            if (c[0] == kNone || c[1] == kNone || c[2] == kNone) continue;
            if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) continue;  // collapses anyway
            const ivec3 g0 = grid_of(c[0]), g1 = grid_of(c[1]), g2 = grid_of(c[2]);
            int axis = -1;
            for (int k = 0; k < 3; ++k)
                if (g0[k] == g1[k] && g1[k] == g2[k]) axis = k;
            if (axis < 0) continue;  // across a cube: no other cube can make it
            const ivec3 lo = min(g0, min(g1, g2));
            const vec3 e = cross(vec3(g1 - g0), vec3(g2 - g0));  // small integers: exact
            std::sort(c.begin(), c.end());
            keys.push_back({((std::uint64_t(lo.z) * n_.y + lo.y) * n_.x + lo.x) * 3 + axis, c,
                            e[axis] > 0, t});
        }
        std::sort(keys.begin(), keys.end(), [](const Key& x, const Key& y) {
            return x.face != y.face ? x.face < y.face
                   : x.c != y.c     ? x.c < y.c
                   : x.up != y.up   ? x.up < y.up
                                    : x.t < y.t;
        });
        for (size_t i = 0; i < keys.size();) {
            size_t j = i;
            int up = 0;
            while (j < keys.size() && keys[j].face == keys[i].face) up += keys[j++].up;
            if (j - i == 4 && up == 2) {  // the quad from both sides
                Sheet sh;
                for (size_t k = i; k < j; ++k) sh.tris.push_back(keys[k].t);
                for (size_t k = i; k < j; ++k)
                    for (size_t q = i; q < j; ++q) join(sh, keys[k].t, keys[q].t);
                sheets_.push_back(std::move(sh));
            } else {
                for (size_t k = i; k + 1 < j; ++k)
                    if (keys[k].c == keys[k + 1].c && keys[k].up != keys[k + 1].up) {
                        Sheet sh;
                        sh.tris = {keys[k].t, keys[k + 1].t};
                        join(sh, keys[k].t, keys[k + 1].t);
                        sheets_.push_back(std::move(sh));
                        ++k;
                    }
            }
            i = j;
        }
    }
    void join(Sheet& sh, std::uint32_t a, std::uint32_t b) const {  // b's corners onto a's
        for (std::uint32_t v : mesh_.triangles[b])
            for (std::uint32_t u : mesh_.triangles[a])
                if (u != v && corner_of_[u] == corner_of_[v]) sh.joins.push_back({u, v});
    }
    void apply(const Sheet& sh) {
        for (std::uint32_t t : sh.tris) drop_[t] = 1;
        for (const auto& [a, b] : sh.joins) sets_.unite(a, b);
    }

    /// Each set becomes its smallest vertex, at its corner exactly; vertices no triangle keeps
    /// (a sheet's inner corners) go.
    void finish(dvec3 origin, dvec3 spacing, McStats& st) {
        std::vector<std::uint32_t> compact(mesh_.positions.size(), kNoVertex);
        size_t w = 0;
        for (size_t t = 0; t < mesh_.triangles.size(); ++t) {
            if (drop_[t]) continue;
            const auto& tri = mesh_.triangles[t];
            std::array<std::uint32_t, 3> r{sets_.find(tri[0]), sets_.find(tri[1]),
                                           sets_.find(tri[2])};
            if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2]) {
                ++st.dropped_triangles;
                continue;
            }
            for (std::uint32_t v : r) compact[v] = 0;  // kept
            mesh_.triangles[w++] = r;
        }
        mesh_.triangles.resize(w);
        std::uint32_t kept = 0;
        for (std::uint32_t v = 0; v < std::uint32_t(compact.size()); ++v) {
            if (compact[v] == kNoVertex) continue;
            vec3 p = mesh_.positions[v];
            if (apart_[v]) {  // off its corner, along its edge
                const int axis = (way_[v] - 1) / 2;
                p[axis] += float(spacing[axis] * 0x1p-10 * (way_[v] % 2 == 0 ? 1.0 : -1.0));
            } else if (corner_of_[v] != kNone) {
                p = vec3(origin + spacing * dvec3(grid_of(corner_of_[v])));
            }
            compact[v] = kept, mesh_.positions[kept++] = p;
        }
        mesh_.positions.resize(kept);
        for (auto& t : mesh_.triangles)
            for (auto& v : t) v = compact[v];
    }
};
}  // namespace

Mesh marching_cubes(const float* values, ivec3 n, const McSettings& s, McStats* stats) {
    if (n.x < 2 || n.y < 2 || n.z < 2)
        throw std::invalid_argument("marching_cubes: the grid is " + std::to_string(n.x) + " x " +
                                    std::to_string(n.y) + " x " + std::to_string(n.z) +
                                    "; it needs at least 2 points per axis");
    if (!(s.spacing.x > 0 && s.spacing.y > 0 && s.spacing.z > 0) || !all_finite(s.spacing) ||
        !all_finite(s.origin))
        throw std::invalid_argument("marching_cubes: spacing (" + std::to_string(s.spacing.x) +
                                    ", " + std::to_string(s.spacing.y) + ", " +
                                    std::to_string(s.spacing.z) + ") and origin (" +
                                    std::to_string(s.origin.x) + ", " + std::to_string(s.origin.y) +
                                    ", " + std::to_string(s.origin.z) +
                                    "): the spacing must be positive and finite, the origin "
                                    "finite");
    if (!std::isfinite(s.iso))
        throw std::invalid_argument("marching_cubes: iso is " + std::to_string(s.iso) +
                                    "; it must be a finite value");
    if (double(n.x) * n.y * n.z > double(std::numeric_limits<std::uint32_t>::max()) / 4)
        throw std::invalid_argument("marching_cubes: grid too large for 32-bit vertex indices");
    Mesher m{values, n.x, n.y, n.z, s, dvec3(s.origin), dvec3(s.spacing)};
    // Small grids are not worth a thread start (about as long as meshing 64^3 points).
    const int threads =
        s.threads == 0 && double(n.x) * n.y * n.z < 5e5 ? 1 : thread_count(s.threads);
    const int layers = n.z - 1;
    const int count =
        std::max(1, std::min(layers, threads == 1 ? 1 : std::max(threads * 6, layers / 16)));
    std::vector<std::unique_ptr<Slab>> slab_ptrs = kept_slabs().take(size_t(count));
    std::vector<Slab*> slabs;
    for (int i = 0; i < count; ++i) {
        Slab& sl = *slab_ptrs[size_t(i)];
        sl.pos.clear(), sl.tris.clear(), sl.corners.clear();  // keeps their capacity
        sl.z0 = int(long(layers) * i / count);
        sl.z1 = int(long(layers) * (i + 1) / count);
        sl.last = i + 1 == count;
        sl.bottom_end = sl.top_begin = 0, sl.nan_cubes = 0;
        slabs.push_back(&sl);
    }
    std::vector<std::unique_ptr<Work>> work = kept_work().take(size_t(std::min(threads, count)));
    parallel_for(count, threads,
                 [&](int i, int worker) { m.run((*slabs[size_t(i)]), *work[size_t(worker)]); });
    kept_work().give_back(work);

    std::vector<std::uint32_t> voff(static_cast<size_t>(count) + 1, 0);
    std::vector<size_t> toff(static_cast<size_t>(count) + 1, 0);
    for (int i = 0; i < count; ++i) {
        const Slab& sl = (*slabs[size_t(i)]);
        if (!sl.last && sl.pos.size() - sl.top_begin != (*slabs[size_t(i + 1)]).bottom_end)
            throw std::logic_error("marching_cubes: slab layers disagree (a kit bug)");
        voff[size_t(i + 1)] = voff[size_t(i)] + sl.top_begin;
        toff[size_t(i + 1)] = toff[size_t(i)] + sl.tris.size();
    }
    // Remap each slab's triangles in place (its top layer's vertices are the next slab's
    // bottom ones), then append: no zero-filling of the output, one pass over it.
    parallel_for(count, threads, [&](int i, int) {
        Slab& sl = (*slabs[size_t(i)]);
        const std::uint32_t own = voff[size_t(i)], next = voff[size_t(i + 1)], top = sl.top_begin;
        for (auto& t : sl.tris)
            for (auto& k : t) k = k < top ? own + k : next + (k - top);
    });
    Mesh mesh;
    mesh.positions.reserve(voff.back());
    mesh.triangles.reserve(toff.back());
    for (const Slab* sp : slabs) {
        const Slab& sl = *sp;
        mesh.positions.insert(mesh.positions.end(), sl.pos.begin(), sl.pos.begin() + sl.top_begin);
        mesh.triangles.insert(mesh.triangles.end(), sl.tris.begin(), sl.tris.end());
    }
    McStats st;
    st.cubes = long(n.x - 1) * (n.y - 1) * (n.z - 1);
    std::vector<std::pair<std::uint64_t, std::uint32_t>> corners;
    for (int i = 0; i < count; ++i) {
        const Slab& sl = (*slabs[size_t(i)]);
        st.nan_cubes += sl.nan_cubes;
        for (auto [id, local] : sl.corners)
            if (local < sl.top_begin) corners.push_back({id, voff[size_t(i)] + local});
    }
    slabs.clear();
    kept_slabs().give_back(slab_ptrs);
    st.corner_vertices = long(corners.size());
    if (!corners.empty()) Welder(mesh, corners, n).run(m.origin, m.spacing, st);
    if (stats) *stats = st;
    return mesh;
}

Mesh marching_cubes(const Grid3& g, const McSettings& s, McStats* stats) {
    if (g.values.size() !=
        size_t(std::max(g.nx, 0)) * size_t(std::max(g.ny, 0)) * size_t(std::max(g.nz, 0)))
        throw std::invalid_argument("marching_cubes: the grid has " +
                                    std::to_string(g.values.size()) + " values, not nx * ny * nz");
    return marching_cubes(g.values.data(), {g.nx, g.ny, g.nz}, s, stats);
}

}  // namespace kit
