// prune_boxes' kernel (prune.cpp), included once per instruction set inside a namespace of its
// own and compiled for it: the operations of interval.cpp, sixteen boxes per instruction in
// vectors of 16 floats (one AVX-512 register, two AVX2 or four SSE ones), lane for lane the same
// floats (the same roundings outward, the same NaN rules, std::min / std::max's choice of
// operand), so the renderer's decisions are those of the scalar pass (tests/kit/expression_test).
// Every helper is compiled with the kernel's instruction set: a helper compiled for the baseline
// would have its 64-byte vectors split into scalars before it is inlined.
typedef float F16 __attribute__((vector_size(64), aligned(64)));
typedef int I16 __attribute__((vector_size(64), aligned(64)));
struct R16 {
    F16 lo, hi;
    I16 nan;  ///< -1 where maybe NaN
};
constexpr float kInf = __builtin_inff();
inline F16 splat(float v) { return F16{} + v; }
inline F16 fabs16(const F16& x) { return (F16)((I16)x & 0x7fffffff); }
inline F16 down16(const F16& x) {
    const F16 r = x - (fabs16(x) * 0x1p-23f + 0x1p-149f);
    return r == r ? r : x;
}
inline F16 up16(const F16& x) {
    const F16 r = x + (fabs16(x) * 0x1p-23f + 0x1p-149f);
    return r == r ? r : x;
}
inline R16 unknown_where(const R16& r, const I16& bad) {
    return {bad ? splat(-kInf) : r.lo, bad ? splat(kInf) : r.hi, bad ? I16{} - 1 : r.nan};
}
inline R16 outward16(const F16& lo, const F16& hi, const I16& nan) {
    return unknown_where({down16(lo), up16(hi), nan}, (lo != lo) | (hi != hi));
}
inline I16 malformed16(const R16& a) { return ~(a.lo <= a.hi); }
inline F16 min16(const F16& x, const F16& y) { return y < x ? y : x; }  // std::min(x, y)
inline F16 max16(const F16& x, const F16& y) { return x < y ? y : x; }  // std::max(x, y)
inline R16 add16(const R16& a, const R16& b) {
    const I16 nan =
        a.nan | b.nan | ((a.hi == kInf) & (b.lo == -kInf)) | ((a.lo == -kInf) & (b.hi == kInf));
    R16 r = outward16(a.lo + b.lo, a.hi + b.hi, nan);
    const I16 pos = (a.lo >= 0.0f) & (b.lo >= 0.0f);
    r.lo = pos ? max16(r.lo, splat(0.0f)) : r.lo;
    return unknown_where(r, malformed16(a) | malformed16(b));
}
inline R16 neg16(const R16& a) { return {-a.hi, -a.lo, a.nan}; }
inline R16 mul16(const R16& a, const R16& b) {
    const F16 p0 = a.lo * b.lo, p1 = a.lo * b.hi, p2 = a.hi * b.lo, p3 = a.hi * b.hi;
    const I16 corner_nan = (p0 != p0) | (p1 != p1) | (p2 != p2) | (p3 != p3);
    I16 nan = a.nan | b.nan;
    const I16 zero_a = (a.lo <= 0.0f) & (a.hi >= 0.0f), zero_b = (b.lo <= 0.0f) & (b.hi >= 0.0f);
    const I16 inf_a = (fabs16(a.lo) == kInf) | (fabs16(a.hi) == kInf);
    const I16 inf_b = (fabs16(b.lo) == kInf) | (fabs16(b.hi) == kInf);
    nan |= (zero_a & inf_b) | (zero_b & inf_a);
    // std::min({p0, p1, p2, p3}): the first of the smallest; std::max: the first of the largest
    const F16 lo = min16(min16(min16(p0, p1), p2), p3);
    F16 hi = p0;
    hi = hi < p1 ? p1 : hi, hi = hi < p2 ? p2 : hi, hi = hi < p3 ? p3 : hi;
    return unknown_where(outward16(lo, hi, nan), malformed16(a) | malformed16(b) | corner_nan);
}
inline R16 square16(const R16& a) {
    const I16 pos = a.lo >= 0.0f, neg = ~pos & (a.hi <= 0.0f);
    const F16 mlo = pos ? a.lo : neg ? -a.hi : splat(0.0f);
    const F16 mhi = pos ? a.hi : neg ? -a.lo : max16(-a.lo, a.hi);
    R16 r = outward16(mlo * mlo, mhi * mhi, a.nan);
    r.lo = max16(r.lo, splat(0.0f));
    return unknown_where(r, malformed16(a));
}
inline R16 sqrt16(const R16& a) {
    // A lane whose lo is below 0 may be NaN, with the roots of [0, hi] beside; one all below 0
    // is unknown. The roots are taken of lo and hi clamped at 0 (std::max(x, 0.0f), as the
    // scalar pass), so that the loop is one vector square root per bound.
    const F16 lo0 = max16(a.lo, splat(0.0f)), hi0 = max16(a.hi, splat(0.0f));
    F16 lo, hi;
    for (int i = 0; i < 16; ++i) lo[i] = __builtin_sqrtf(lo0[i]), hi[i] = __builtin_sqrtf(hi0[i]);
    R16 r = outward16(lo, hi, a.nan | (a.lo < 0.0f));
    r.lo = max16(r.lo, splat(0.0f));
    return unknown_where(r, malformed16(a) | (a.hi < 0.0f));
}
// glm's min and max return their first operand where either is NaN (interval.cpp's min, max)
inline R16 rmin16(const R16& a, const R16& b) {
    return unknown_where({min16(a.lo, b.lo), b.nan ? a.hi : min16(a.hi, b.hi), a.nan},
                         malformed16(a) | malformed16(b));
}
inline R16 rmax16(const R16& a, const R16& b) {
    return unknown_where({b.nan ? a.lo : max16(a.lo, b.lo), max16(a.hi, b.hi), a.nan},
                         malformed16(a) | malformed16(b));
}
/// Lane i's bit (1 << i) where mask lane i is set.
inline unsigned lane_bits(const I16& mask) {
    typedef int I8 __attribute__((vector_size(32)));
    typedef int I4 __attribute__((vector_size(16)));
    const I16 v = mask & I16{1 << 0, 1 << 1, 1 << 2,  1 << 3,  1 << 4,  1 << 5,  1 << 6,  1 << 7,
                             1 << 8, 1 << 9, 1 << 10, 1 << 11, 1 << 12, 1 << 13, 1 << 14, 1 << 15};
    // Halves by memcpy, which every compiler turns into register extracts (GCC 11 has no
    // __builtin_shufflevector).
    I8 h[2];
    std::memcpy(h, &v, sizeof v);
    const I8 hh = h[0] | h[1];
    I4 q[2];
    std::memcpy(q, &hh, sizeof hh);
    const I4 qq = q[0] | q[1];
    return unsigned(qq[0] | qq[1] | qq[2] | qq[3]);
}
inline R16 range16(const Interval (&v)[kPruneBoxes]) {
    R16 r;
    for (int i = 0; i < 16; ++i)
        r.lo[i] = v[i].lo, r.hi[i] = v[i].hi, r.nan[i] = v[i].maybe_nan ? -1 : 0;
    return r;
}
inline Interval lane(const R16& r, int i) { return {r.lo[i], r.hi[i], r.nan[i] != 0}; }

void run(const ExprInstr* code, size_t n, const Interval (&x)[kPruneBoxes],
         const Interval (&y)[kPruneBoxes], Interval z, const PruneRules* rules, BoxChoice* choice,
         Interval (&result)[kPruneBoxes], const std::uint8_t* sign) {
    thread_local std::vector<R16> ranges;
    if (ranges.size() < n) ranges.resize(n);
    R16* R = ranges.data();
    const R16 X = range16(x), Y = range16(y);
    const R16 Z{splat(z.lo), splat(z.hi), I16{} - (z.maybe_nan ? 1 : 0)};
    const bool custom_min = rules && rules->min, custom_max = rules && rules->max;
    for (size_t k = 0; k < n; ++k) {
        const ExprInstr& in = code[k];
        BoxChoice c{0, 0};
        switch (in.op) {
        case Op::var_x: R[k] = X; break;
        case Op::var_y: R[k] = Y; break;
        case Op::var_z: R[k] = Z; break;
        case Op::constant: R[k] = {splat(in.c), splat(in.c), I16{} - (in.c != in.c ? 1 : 0)}; break;
        case Op::add: R[k] = add16(R[in.a], R[in.b]); break;
        case Op::sub: R[k] = add16(R[in.a], neg16(R[in.b])); break;
        case Op::mul: R[k] = mul16(R[in.a], R[in.b]); break;
        case Op::neg: R[k] = neg16(R[in.a]); break;
        case Op::square: R[k] = square16(R[in.a]); break;
        case Op::sqrt: R[k] = sqrt16(R[in.a]); break;
        case Op::min:
        case Op::max: {
            const R16 A = R[in.a], B = R[in.b];
            R16 r = in.op == Op::min ? rmin16(A, B) : rmax16(A, B);
            if (!(in.op == Op::min ? custom_min : custom_max)) {
                // prune_min / prune_max, sixteen boxes at once: min: a when b.lo >= a.hi (NaN or
                // not: glm returns a then), b when b.hi < a.lo and neither may be NaN; max: a when
                // a.lo >= b.hi, b when a.hi < b.lo and neither may be NaN.
                const I16 formed = ~(malformed16(A) | malformed16(B)), ok = ~(A.nan | B.nan);
                I16 pick_a = formed & (in.op == Op::min ? B.lo >= A.hi : A.lo >= B.hi);
                I16 pick_b = formed & ok & ~pick_a & (in.op == Op::min ? B.hi < A.lo : A.hi < B.lo);
                I16 known = I16{};  // the sign rules (prune.hpp): where the sign is all we ask
                if (sign && sign[k]) {
                    const I16 sure = formed & ok;
                    const bool mn = in.op == Op::min;
                    known = sure &
                            (mn ? (A.hi < 0.0f) | (B.hi < 0.0f) : (A.lo >= 0.0f) | (B.lo >= 0.0f));
                    pick_a = (pick_a | (sure & (mn ? B.lo >= 0.0f : B.hi < 0.0f))) & ~known;
                    pick_b =
                        (pick_b | (sure & (mn ? A.lo >= 0.0f : A.hi < 0.0f))) & ~known & ~pick_a;
                }
                const F16 konst = splat(in.op == Op::min ? -1.0f : 1.0f);
                r.lo = known ? konst : pick_a ? A.lo : pick_b ? B.lo : r.lo;
                r.hi = known ? konst : pick_a ? A.hi : pick_b ? B.hi : r.hi;
                r.nan = known ? I16{} : pick_a ? A.nan : pick_b ? B.nan : r.nan;
                c = {std::uint16_t(lane_bits(pick_a | known)),
                     std::uint16_t(lane_bits(pick_b | known))};
                R[k] = r;
                break;
            }
            unsigned ca = 0, cb = 0;
            for (int i = 0; i < 16; ++i) {
                const Interval a = lane(A, i), b = lane(B, i);
                const Choice ch = in.op == Op::min ? rules->min(a, b) : rules->max(a, b);
                if (ch == Choice::both) continue;
                const R16& w = ch == Choice::a ? A : B;
                r.lo[i] = w.lo[i], r.hi[i] = w.hi[i], r.nan[i] = w.nan[i];
                (ch == Choice::a ? ca : cb) |= 1u << i;
            }
            c = {std::uint16_t(ca), std::uint16_t(cb)};
            R[k] = r;
            break;
        }
        default: R[k] = unknown_where(R16{}, I16{} - 1); break;
        }
        choice[k] = c;
    }
    for (int i = 0; i < 16; ++i) result[i] = n ? lane(R[n - 1], i) : Interval::point(kInf);
}
