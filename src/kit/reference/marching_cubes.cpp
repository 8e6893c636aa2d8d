// The engine's marching cubes. How the fast mesher works:
//   the grid is cut into z-slabs, meshed on all cores; each slab walks its cell layers with two
//   point layers (A below, B above) holding each point's class as bits (below iso, NaN; 64
//   points to a word) and the vertex index of every crossing on the x and y edges of that layer,
//   plus one array for the z edges between them, so each crossing is computed once and shared by
//   the (up to) four cubes around its edge. The grid's values are read once to make the bits
//   (a slab's bottom layer also by the slab below), then only at the crossings; an edge
//   crosses where its ends' bits differ and a cube has triangles where its corners' do, both
//   found 64 at a time, so only crossings and cubes with triangles are visited. Rows whose
//   points are all on one side are skipped whole.
//   A slab also computes the crossings of the layer on its top, in the same order as the next
//   slab does for its bottom layer; the merge drops the copy and points at the next slab's, so
//   the mesh is the same for any number of threads. Crossings that landed on grid corners are
//   welded at the end (the policy in marching_cubes.hpp), by arrays of those vertices only.
// Index: per-cube steps · slabs · merge and weld. The 3D fields and mesh_error are
// kit/fields3d.cpp; the single-cube figure kit/cube_figure.cpp.
#include "kit/marching_cubes.hpp"

#include "kit/parallel.hpp"

#include <algorithm>
#include <bit>
#ifdef __SSE2__
#include <emmintrin.h>
#include <xmmintrin.h>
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

constexpr std::uint32_t kNoVertex = 0xffffffffu;

// Scratch arrays, allocated once per worker and never zero-filled: an entry is only read
// where the bits say it was written.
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

// One layer of grid points as bits: per row, `words` 64-bit words, bit x of the row for point
// x; `below` set where the value is below iso, `nan` where it is NaN (bits past nx are 0).
// Per row its class: all above, all below, or mixed (NaN counts as mixed). With them, the
// vertex of every crossing on the layer's x and y edges.
constexpr std::uint8_t kRowAbove = 0, kRowBelow = 1, kRowMixed = 2;
struct Layer {
    Scratch<std::uint64_t> below, nan;
    Scratch<std::uint8_t> row;
    Scratch<std::int32_t> xe, ye;
    bool has_nan = false;
};

struct Work {  // one worker's scratch
    Layer a, b;
    Scratch<std::int32_t> ze;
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

// The case index (bit i: corner i of mc::corner_offset below) from the cube's corner pairs
// (x, x + 1) of its rows (y, z), (y + 1, z), (y, z + 1), (y + 1, z + 1), two bits each.
struct CaseLut {
    std::uint8_t v[256];
    CaseLut() {
        for (int l = 0; l < 256; ++l)  // corners 2 and 3, 6 and 7 run against x
            v[l] = std::uint8_t((l & 0x33) | (l >> 3 & 1) << 2 | (l >> 2 & 1) << 3 |
                                (l >> 7 & 1) << 6 | (l >> 6 & 1) << 7);
    }
};
const CaseLut kCase;

// Word w of a row of bits shifted down by one point: bit x holds point x + 1.
inline std::uint64_t next_point(const std::uint64_t* row, int w, int words) {
    return row[w] >> 1 | (w + 1 < words ? row[w + 1] << 63 : 0);
}
// Points x and x + 1 of a row of bits, as bits 0 and 1.
inline unsigned two_points(const std::uint64_t* row, int x) {
    const int w = x >> 6, b = x & 63;
    return unsigned((b < 63 ? row[w] >> b : row[w] >> 63 | row[w + 1] << 1) & 3);
}
// Calls f(x) for each set bit of word w, lowest first.
template <class F> inline void each_bit(std::uint64_t bits, int w, F&& f) {
    for (; bits; bits &= bits - 1) f(64 * w + std::countr_zero(bits));
}

struct Mesher {
    const float* v;
    int nx, ny, nz;
    McSettings s;
    dvec3 origin, spacing;
    int words = (nx + 63) / 64;  ///< per row of bits
    /// Word w's points x that start an edge or a cube along x (x + 1 < nx), and all its points.
    std::uint64_t starts(int w) const {
        const int left = nx - 1 - 64 * w;
        return left >= 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << left) - 1;
    }
    std::uint64_t points(int w) const {
        const int left = nx - 64 * w;
        return left >= 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << left) - 1;
    }

    // The bits of a layer: 16 points at a time, compared, packed to bytes, their signs gathered.
    void classify(Layer& L, int z) const {
        L.has_nan = false;
        const float iso = s.iso;
        for (int iy = 0; iy < ny; ++iy) {
            const float* src = v + (size_t(z) * ny + iy) * nx;
            std::uint64_t* below = L.below.data() + size_t(iy) * words;
            std::uint64_t* nan = L.nan.data() + size_t(iy) * words;
            bool row_nan = false;
            std::uint64_t any = 0, all = ~std::uint64_t(0);
#ifdef __SSE2__
            const __m128 viso = _mm_set1_ps(iso);
            __m128 vnan = _mm_setzero_ps();  // lanes where a NaN was seen (unordered pairs)
#endif
            for (int w = 0; w < words; ++w) {
                const int x0 = 64 * w, x1 = std::min(x0 + 64, nx);
                std::uint64_t bits = 0;
                int x = x0;
#ifdef __SSE2__
                for (; x + 16 <= x1; x += 16) {
                    // 16 KB ahead: the stream pauses at each layer's edges and cubes, and the
                    // hardware's prefetch alone restarts late (about 10% of classifying)
                    _mm_prefetch(reinterpret_cast<const char*>(
                                     reinterpret_cast<std::uintptr_t>(src + x) + 16384),
                                 _MM_HINT_T0);
                    const __m128 a = _mm_loadu_ps(src + x), b = _mm_loadu_ps(src + x + 4);
                    const __m128 c = _mm_loadu_ps(src + x + 8), d = _mm_loadu_ps(src + x + 12);
                    const __m128i lt =
                        _mm_packs_epi16(_mm_packs_epi32(_mm_castps_si128(_mm_cmplt_ps(a, viso)),
                                                        _mm_castps_si128(_mm_cmplt_ps(b, viso))),
                                        _mm_packs_epi32(_mm_castps_si128(_mm_cmplt_ps(c, viso)),
                                                        _mm_castps_si128(_mm_cmplt_ps(d, viso))));
                    bits |= std::uint64_t(unsigned(_mm_movemask_epi8(lt))) << (x - x0);
                    vnan = _mm_or_ps(vnan, _mm_or_ps(_mm_cmpunord_ps(a, b), _mm_cmpunord_ps(c, d)));
                }
#endif
                for (; x < x1; ++x) {
                    bits |= std::uint64_t(src[x] < iso) << (x - x0);
                    row_nan |= src[x] != src[x];
                }
                below[w] = bits;
                any |= bits, all &= bits | ~points(w);
            }
#ifdef __SSE2__
            row_nan |= _mm_movemask_ps(vnan) != 0;
#endif
            L.row[size_t(iy)] = row_nan || (any != 0 && all != ~std::uint64_t(0)) ? kRowMixed
                                : any != 0                                        ? kRowBelow
                                                                                  : kRowAbove;
            for (int w = 0; w < words; ++w) nan[w] = 0;
            if (!row_nan) continue;
            L.has_nan = true;
            for (int x = 0; x < nx; ++x) nan[x >> 6] |= std::uint64_t(src[x] != src[x]) << (x & 63);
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

    // An edge crosses where its ends differ in `below` and neither is NaN: whole words at once.
    void edges_xy(Slab& sl, Layer& L, int z) const {
        const float* layer = v + size_t(z) * ny * nx;
        for (int iy = 0; iy < ny; ++iy) {
            if (L.row[size_t(iy)] != kRowMixed) continue;  // a row of one side crosses nowhere
            const std::uint64_t* b = L.below.data() + size_t(iy) * words;
            const std::uint64_t* n = L.nan.data() + size_t(iy) * words;
            const float* f = layer + size_t(iy) * nx;
            std::int32_t* xe = L.xe.data() + size_t(iy) * nx;
            for (int w = 0; w < words; ++w)
                each_bit((b[w] ^ next_point(b, w, words)) & ~(n[w] | next_point(n, w, words)) &
                             starts(w),
                         w, [&](int ix) {
                             xe[ix] = std::int32_t(vertex(sl, ix, iy, z, 0, f[ix], f[ix + 1]));
                         });
        }
        for (int iy = 0; iy + 1 < ny; ++iy) {
            if (L.row[size_t(iy)] != kRowMixed && L.row[size_t(iy)] == L.row[size_t(iy + 1)])
                continue;
            const std::uint64_t* b = L.below.data() + size_t(iy) * words;
            const std::uint64_t* n = L.nan.data() + size_t(iy) * words;
            const float* f = layer + size_t(iy) * nx;
            std::int32_t* ye = L.ye.data() + size_t(iy) * nx;
            for (int w = 0; w < words; ++w)
                each_bit((b[w] ^ b[w + words]) & ~(n[w] | n[w + words]), w, [&](int ix) {
                    ye[ix] = std::int32_t(vertex(sl, ix, iy, z, 1, f[ix], f[ix + nx]));
                });
        }
    }

    void edges_z(Slab& sl, const Layer& A, const Layer& B, int z, Scratch<std::int32_t>& ze) const {
        const float* fa = v + size_t(z) * ny * nx;
        const float* fb = fa + size_t(ny) * nx;
        for (int iy = 0; iy < ny; ++iy) {
            if (A.row[size_t(iy)] != kRowMixed && A.row[size_t(iy)] == B.row[size_t(iy)]) continue;
            const size_t r = size_t(iy) * words, row = size_t(iy) * nx;
            for (int w = 0; w < words; ++w)
                each_bit((A.below[r + w] ^ B.below[r + w]) & ~(A.nan[r + w] | B.nan[r + w]), w,
                         [&](int ix) {
                             const size_t i = row + size_t(ix);
                             ze[i] = std::int32_t(vertex(sl, ix, iy, z, 2, fa[i], fb[i]));
                         });
        }
    }

    // The cubes between layers A and B: a cube has triangles when its eight corners are not all
    // on one side, found for 64 cubes at a time from the four rows of points around them.
    void cells(Slab& sl, const Layer& A, const Layer& B, const Scratch<std::int32_t>& ze) const {
        const bool nan = A.has_nan || B.has_nan;
        const bool flip = s.outside == Outside::above;  // the table's normals point below
        const std::int32_t* base[12] = {A.xe.data(), A.ye.data(), A.xe.data(), A.ye.data(),
                                        B.xe.data(), B.ye.data(), B.xe.data(), B.ye.data(),
                                        ze.data(),   ze.data(),   ze.data(),   ze.data()};
        const size_t off[12] = {0, 1, size_t(nx),     0,         0, 1, size_t(nx), 0,
                                0, 1, size_t(nx) + 1, size_t(nx)};
        for (int iy = 0; iy + 1 < ny; ++iy) {
            const std::uint8_t c = A.row[size_t(iy)];
            if (c != kRowMixed && A.row[size_t(iy + 1)] == c && B.row[size_t(iy)] == c &&
                B.row[size_t(iy + 1)] == c)
                continue;  // the four rows all on one side: no cube of theirs crosses
            // the corners' rows: (y, z) = (iy, A), (iy + 1, A), (iy, B), (iy + 1, B)
            const size_t r = size_t(iy) * words;
            const std::uint64_t *a0 = A.below.data() + r, *a1 = a0 + words,
                                *b0 = B.below.data() + r, *b1 = b0 + words;
            const size_t row0 = size_t(iy) * nx;
            const std::int32_t* edge[12];  // per cube edge, its vertices along this cube row
            for (int e = 0; e < 12; ++e) edge[e] = base[e] + row0 + off[e];
            for (int w = 0; w < words; ++w) {
                // cube x: its corners x and x + 1 of the four rows, against corner 0
                const std::uint64_t p = a0[w];
                std::uint64_t mixed =
                    ((a1[w] ^ p) | (b0[w] ^ p) | (b1[w] ^ p) | (next_point(a0, w, words) ^ p) |
                     (next_point(a1, w, words) ^ p) | (next_point(b0, w, words) ^ p) |
                     (next_point(b1, w, words) ^ p)) &
                    starts(w);
                if (nan) {
                    const std::uint64_t* n[4] = {A.nan.data() + r, A.nan.data() + r + words,
                                                 B.nan.data() + r, B.nan.data() + r + words};
                    std::uint64_t any = 0;
                    for (const std::uint64_t* q : n) any |= q[w] | next_point(q, w, words);
                    any &= starts(w);
                    sl.nan_cubes += std::popcount(any);
                    mixed &= ~any;
                }
                each_bit(mixed, w, [&](int ix) {
                    const unsigned l = two_points(a0, ix) | two_points(a1, ix) << 2 |
                                       two_points(b0, ix) << 4 | two_points(b1, ix) << 6;
                    const int c = kCase.v[l];
                    const mc::TriRow& row = mc::tri_table[size_t(c)];
                    for (int k = 0; row[size_t(k)] >= 0; k += 3) {
                        const std::uint32_t i0 = std::uint32_t(edge[row[size_t(k)]][ix]),
                                            i1 = std::uint32_t(edge[row[size_t(k + 1)]][ix]),
                                            i2 = std::uint32_t(edge[row[size_t(k + 2)]][ix]);
                        sl.tris.push_back(flip ? std::array<std::uint32_t, 3>{i0, i2, i1}
                                               : std::array<std::uint32_t, 3>{i0, i1, i2});
                    }
                });
            }
        }
    }

    void run(Slab& sl, Work& w) const {
        const size_t n = size_t(nx) * ny, bits = size_t(words) * ny;
        for (Layer* L : {&w.a, &w.b})
            L->below.ensure(bits), L->nan.ensure(bits), L->row.ensure(size_t(ny)), L->xe.ensure(n),
                L->ye.ensure(n);
        w.ze.ensure(n);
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
            cells(sl, *pa, *pb, w.ze);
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
        : mesh_(mesh), n_(n), is_corner_(mesh.positions.size() / 64 + 1, 0),
          rank_(is_corner_.size(), 0), cv_(corners.size()), corner_of_(corners.size()),
          way_(corners.size()), sets_(corners.size()), drop_(mesh.triangles.size(), 0) {
        for (const auto& c : corners)
            is_corner_[c.second >> 6] |= std::uint64_t(1) << (c.second & 63);
        for (size_t w = 1; w < is_corner_.size(); ++w)
            rank_[w] = rank_[w - 1] + std::uint32_t(std::popcount(is_corner_[w - 1]));
        for (const auto& [id, v] : corners) {
            const int l = local(v);
            cv_[size_t(l)] = v, corner_of_[size_t(l)] = id & kId,
            way_[size_t(l)] = std::uint8_t(id >> 56);
        }
        for (std::uint32_t t = 0; t < std::uint32_t(mesh.triangles.size()); ++t) {
            const auto& tri = mesh.triangles[t];
            if (on_corner(tri[0]) || on_corner(tri[1]) || on_corner(tri[2])) touch_.push_back(t);
        }
    }

    void run(dvec3 origin, dvec3 spacing, McStats& st) {
        join_zero_edges();
        // Sets that pinch on their own: their crossings stay apart, off the corner.
        const std::vector<char> pinched = pinches();
        apart_.assign(cv_.size(), 0);
        for (std::uint32_t l = 0; l < std::uint32_t(cv_.size()); ++l)
            apart_[l] = pinched[sets_.find(l)];
        for (std::uint32_t l = 0; l < std::uint32_t(cv_.size()); ++l)
            if (apart_[l]) sets_.up[l] = l, corner_of_[l] = kNone;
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
                        if (p[size_t(local(find(a)))]) on[k] = 0, any = true;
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
    ivec3 n_;
    // The corner vertices (those of `corners`) have a local index, their rank by vertex: the
    // welder's arrays are theirs, not the whole mesh's (most vertices are on no corner).
    std::vector<std::uint64_t> is_corner_;  ///< a bit per vertex
    std::vector<std::uint32_t> rank_;       ///< corner vertices before each word of is_corner_
    std::vector<std::uint32_t> cv_;         ///< per local index, the vertex
    std::vector<std::uint64_t> corner_of_;
    std::vector<std::uint8_t> way_;
    Sets sets_;  ///< of local indices, so each set is named by its smallest vertex
    std::vector<char> drop_, apart_;
    std::vector<Sheet> sheets_;
    std::vector<std::uint32_t> touch_;  ///< the triangles with a vertex on a corner

    /// Whether vertex v is on a corner (the test comes first: most vertices are not).
    bool on_corner(std::uint32_t v) const { return is_corner_[v >> 6] >> (v & 63) & 1; }
    /// The local index of vertex v, or -1 when it is not on a corner.
    int local(std::uint32_t v) const {
        if (!on_corner(v)) return -1;
        const std::uint64_t below = (std::uint64_t(1) << (v & 63)) - 1;
        return int(rank_[v >> 6] + std::uint32_t(std::popcount(is_corner_[v >> 6] & below)));
    }
    std::uint64_t corner_of(std::uint32_t v) const {
        const int l = local(v);
        return l < 0 ? kNone : corner_of_[size_t(l)];
    }
    /// The vertex naming v's set.
    std::uint32_t find(std::uint32_t v) {
        const int l = local(v);
        return l < 0 ? v : cv_[sets_.find(std::uint32_t(l))];
    }
    void unite(std::uint32_t a, std::uint32_t b) {  // both on corners
        sets_.unite(std::uint32_t(local(a)), std::uint32_t(local(b)));
    }

    void join_zero_edges() {
        for (std::uint32_t t : touch_)
            for (int k = 0; k < 3; ++k)
                for (int j = k + 1; j < 3; ++j)
                    if (const auto& tri = mesh_.triangles[t];
                        corner_of(tri[k]) != kNone && corner_of(tri[k]) == corner_of(tri[j]))
                        unite(tri[k], tri[j]);
    }

    /// Per set (by the local index of its name): whether its one vertex would have an edge of
    /// three or more of the triangles kept.
    std::vector<char> pinches() {
        const size_t nl = cv_.size();
        std::vector<std::uint32_t> members(nl, 0);
        for (std::uint32_t l = 0; l < std::uint32_t(nl); ++l) ++members[sets_.find(l)];
        const auto members_of = [&](std::uint32_t r) {  // r names a set
            const int l = local(r);
            return l < 0 ? 0u : members[size_t(l)];
        };
        std::vector<std::pair<std::uint32_t, std::uint32_t>> ends;  // (set, the edge's far end)
        for (std::uint32_t t : touch_) {
            if (drop_[t]) continue;
            std::array<std::uint32_t, 3> m = mesh_.triangles[t];
            bool welded = false;
            for (auto& v : m) {
                const std::uint32_t r = find(v);
                welded |= r != v || members_of(r) >= 2;
                v = r;
            }
            if (!welded || m[0] == m[1] || m[1] == m[2] || m[0] == m[2]) continue;  // collapses
            for (int k = 0; k < 3; ++k)
                if (members_of(m[k]) >= 2)
                    for (int j = 0; j < 3; ++j)
                        if (j != k) ends.push_back({m[k], m[j]});
        }
        std::sort(ends.begin(), ends.end());
        std::vector<char> p(nl, 0);
        for (size_t k = 0; k + 2 < ends.size(); ++k)
            if (ends[k] == ends[k + 2]) p[size_t(local(ends[k].first))] = 1;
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
            std::array<std::uint64_t, 3> c{corner_of(tri[0]), corner_of(tri[1]), corner_of(tri[2])};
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
                if (u != v && corner_of(u) == corner_of(v)) sh.joins.push_back({u, v});
    }
    void apply(const Sheet& sh) {
        for (std::uint32_t t : sh.tris) drop_[t] = 1;
        for (const auto& [a, b] : sh.joins) unite(a, b);
    }

    /// Each set becomes its smallest vertex, at its corner exactly; vertices no triangle keeps
    /// (a sheet's inner corners) go.
    void finish(dvec3 origin, dvec3 spacing, McStats& st) {
        std::vector<std::uint32_t> compact(mesh_.positions.size(), kNoVertex);
        size_t w = 0, next = 0;  // next: the first triangle of touch_ not yet passed
        for (size_t t = 0; t < mesh_.triangles.size(); ++t) {
            std::array<std::uint32_t, 3> r = mesh_.triangles[t];
            // A triangle on no corner stays as it is: it is in no sheet and its three vertices
            // (of three edges of its cube) are apart.
            if (next < touch_.size() && touch_[next] == t) {
                ++next;
                if (drop_[t]) continue;
                r = {find(r[0]), find(r[1]), find(r[2])};
                if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2]) {
                    ++st.dropped_triangles;
                    continue;
                }
            }
            for (std::uint32_t v : r) compact[v] = 0;  // kept
            mesh_.triangles[w++] = r;
        }
        mesh_.triangles.resize(w);
        std::uint32_t kept = 0;
        for (std::uint32_t v = 0; v < std::uint32_t(compact.size()); ++v) {
            if (compact[v] == kNoVertex) continue;
            vec3 p = mesh_.positions[v];
            const int l = local(v);
            if (l >= 0 && apart_[size_t(l)]) {  // off its corner, along its edge
                const int way = way_[size_t(l)], axis = (way - 1) / 2;
                p[axis] += float(spacing[axis] * 0x1p-10 * (way % 2 == 0 ? 1.0 : -1.0));
            } else if (l >= 0 && corner_of_[size_t(l)] != kNone) {
                p = vec3(origin + spacing * dvec3(grid_of(corner_of_[size_t(l)])));
            }
            compact[v] = kept, mesh_.positions[kept++] = p;
        }
        mesh_.positions.resize(kept);
        // vertices before the first that went keep their index
        std::uint32_t same = 0;
        while (same < compact.size() && compact[same] == same) ++same;
        for (auto& t : mesh_.triangles)
            for (auto& v : t)
                if (v >= same) v = compact[v];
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
