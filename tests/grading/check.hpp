// The kit's own checks for the graded tests. A failure reads, in the lab's words, the call with
// every input named, what was expected, what the student's code returned, and the tolerance:
//   sdBox(p = (0.5, 0, 0), b = (1, 0.5, 2)): expected -0.5, got 0 (tolerance 1e-06)
//   case_index(f = {0.2, 0.2, 0.2, 1.5}, iso = 1): expected 8, got 1
// and never Catch's "with expansion: 8 == 1" (which side is mine?) nor "{?}".
//
// Contents
//   1. show(x)          a value as text: numbers (shortest round trip), vectors (x, y, z),
//                       matrices by columns, arrays, vectors, sets, pairs, optionals, functions
//                       (their label), and the kit's Ray, RayResult, Interval, Choice. A lab's
//                       own types print through a kit_show(x) found beside them (ADL).
//   2. KIT_FN           a student's function with its parameters named: calling it returns the
//                       value and the call as text, `sdBox(p = (0.5, 0, 0), b = (1, 0.5, 2))`
//   3. The checks       CHECK_EQ(got, expected), CHECK_NEAR(got, expected, tolerance),
//                       CHECK_NEAR_REL, CHECK_LE/GE/LT/GT(got, bound), CHECK_IN(got, lo, hi),
//                       CHECK_SAYS(condition, got, "what was expected"), CHECK_REFUSES(call,
//                       exception), each with REQUIRE_ (stops the test at the first failure).
//                       `got` is a call of a KIT_FN (its text names the inputs), a part of one
//                       (PART(r, steps): one field of a struct it returned), or any expression.
//   4. Dependent tasks  uses_task(): when task B's check fails, was it task A's function, which
//                       B's code may call, that was wrong on the same inputs? Then the failure
//                       says "uses your case_index (lab04.t3), which is wrong here: ... — fix
//                       lab04.t3 first" (B still fails: no points for it).
// NaN is never near anything, nor equal. An exception thrown by a call (a task not implemented
// yet) ends the test with that exception, as any check would.
#pragma once

#include "grading/catch.hpp"

#include "kit/camera.hpp"
#include "kit/interval.hpp"
#include "kit/math.hpp"
#include "kit/prune.hpp"
#include "kit/task.hpp"
#include "kit/trace.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace kit_check {

// --- 1. show(x) -------------------------------------------------------------------------------

/// The shortest text that reads back as the same value (1.16f -> "1.16", not 1.15999997).
/// A double that is a float (a float's value widened) prints as that float: 0.33333334.
template <class T> std::string text(T x) {
    if constexpr (std::is_same_v<T, bool>) return x ? "true" : "false";
    else if constexpr (std::is_same_v<T, double>) {
        if (std::isfinite(x) && std::abs(x) < 3e38 && double(float(x)) == x) return text(float(x));
        char buf[64];
        auto r = std::to_chars(buf, buf + sizeof buf, x);
        return std::string(buf, r.ptr);
    } else {
        char buf[64];
        auto r = std::to_chars(buf, buf + sizeof buf, x);
        return std::string(buf, r.ptr);
    }
}

/// A function given to a student's function, with the words a failure shows for it:
/// `labelled<float(vec3)>("the unit sphere", f)`. Unlabelled functions show as "a function".
template <class Sig> struct Labelled;
template <class R, class... A> struct Labelled<R(A...)> {
    std::string label;
    std::function<R(A...)> f;
    R operator()(A... a) const { return f(a...); }
};
template <class Sig, class F> std::function<Sig> labelled(std::string label, F f) {
    return Labelled<Sig>{std::move(label), std::function<Sig>(std::move(f))};
}

// Declared first, so that each finds the others (and a lab's kit_show) whatever the nesting.
template <class T> std::string show(const T& x);
template <glm::length_t L, class T, glm::qualifier Q> std::string show(const glm::vec<L, T, Q>& v);
template <glm::length_t C, glm::length_t R, class T, glm::qualifier Q>
std::string show(const glm::mat<C, R, T, Q>& m);
template <class T, std::size_t N> std::string show(const std::array<T, N>& a);
template <class T, class A> std::string show(const std::vector<T, A>& v);
template <class T, class C, class A> std::string show(const std::set<T, C, A>& s);
template <class T, class C, class A> std::string show(const std::multiset<T, C, A>& s);
template <class A, class B> std::string show(const std::pair<A, B>& p);
template <class T> std::string show(const std::optional<T>& o);
template <class R, class... A> std::string show(const std::function<R(A...)>& f);
// Text is a description (a mesh's counts, a field's name): shown as it is.
inline std::string show(const std::string& s) { return s; }
inline std::string show(const char* s) { return s; }

template <class It> std::string show_range(It begin, It end, const char* open, const char* close) {
    constexpr std::size_t most = 24;  // a longer list is cut, with its size
    std::string out = open;
    std::size_t n = 0, size = std::size_t(std::distance(begin, end));
    for (It it = begin; it != end && n < most; ++it, ++n) out += (n ? ", " : "") + show(*it);
    if (size > most) out += ", ... (" + std::to_string(size) + " in all)";
    return out + close;
}

template <class T, class = void> struct has_kit_show : std::false_type {};
template <class T> struct has_kit_show<T, std::void_t<decltype(kit_show(std::declval<const T&>()))>>
    : std::true_type {};

template <class T> std::string show(const T& x) {
    if constexpr (has_kit_show<T>::value) return kit_show(x);
    else if constexpr (std::is_arithmetic_v<T>) return text(x);
    else if constexpr (std::is_enum_v<T>) return text(static_cast<std::underlying_type_t<T>>(x));
    else {
        static_assert(has_kit_show<T>::value, "kit_check::show: no kit_show(x) for this type");
        return "";
    }
}
template <glm::length_t L, class T, glm::qualifier Q> std::string show(const glm::vec<L, T, Q>& v) {
    std::string out = "(";
    for (glm::length_t i = 0; i < L; ++i) out += (i ? ", " : "") + text(v[i]);
    return out + ")";
}
template <glm::length_t C, glm::length_t R, class T, glm::qualifier Q>
std::string show(const glm::mat<C, R, T, Q>& m) {
    std::string out = "columns [";
    for (glm::length_t i = 0; i < C; ++i) out += (i ? ", " : "") + show(m[i]);
    return out + "]";
}
template <class T, std::size_t N> std::string show(const std::array<T, N>& a) {
    return show_range(a.begin(), a.end(), "{", "}");
}
template <class T, class A> std::string show(const std::vector<T, A>& v) {
    return v.empty() ? "{} (none)" : show_range(v.begin(), v.end(), "{", "}");
}
template <class T, class C, class A> std::string show(const std::set<T, C, A>& s) {
    return s.empty() ? "{} (none)" : show_range(s.begin(), s.end(), "{", "}");
}
template <class T, class C, class A> std::string show(const std::multiset<T, C, A>& s) {
    return s.empty() ? "{} (none)" : show_range(s.begin(), s.end(), "{", "}");
}
template <class A, class B> std::string show(const std::pair<A, B>& p) {
    return "{" + show(p.first) + ", " + show(p.second) + "}";
}
template <class T> std::string show(const std::optional<T>& o) {
    return o ? show(*o) : std::string("none (no value)");
}
template <class R, class... A> std::string show(const std::function<R(A...)>& f) {
    if (auto* l = f.template target<Labelled<R(A...)>>()) return l->label;
    return f ? "a function" : "an empty function";
}

// --- 2. KIT_FN: a student's function with its parameters named --------------------------------

/// A value and the call that gave it: `sdBox(p = (0.5, 0, 0), b = (1, 0.5, 2))`.
template <class T> struct Called {
    T value;
    std::string call;
    const T* operator->() const { return &value; }
};
template <class T> struct is_called : std::false_type {};
template <class T> struct is_called<Called<T>> : std::true_type {};

/// The call text of the call last made through a KIT_FN (set before the student's code runs,
/// so a refusal or an exception can name it too).
inline std::string& last_call() {
    static std::string text;
    return text;
}

template <class R, class... A> class Fn {
public:
    Fn(std::string name, R (*f)(A...), std::array<const char*, sizeof...(A)> params)
        : name_(std::move(name)), f_(f), params_(params) {}
    const std::string& name() const { return name_; }

    /// The call as text, every input named: `name(p = (1, 0, 0), r = 0.5)`.
    std::string text_of(const std::decay_t<A>&... a) const {
        std::string out = name_ + "(";
        std::size_t i = 0;
        ((out += (i ? ", " : "") + std::string(params_[i]) + " = " + show(a), ++i), ...);
        return out + ")";
    }
    Called<R> operator()(A... a) const {
        last_call() = text_of(a...);
        std::string call = last_call();
        return {f_(a...), std::move(call)};
    }

private:
    std::string name_;
    R (*f_)(A...);
    std::array<const char*, sizeof...(A)> params_;
};

template <class R, class... A, class... P> Fn<R, A...> fn(const char* name, R (*f)(A...), P... p) {
    static_assert(sizeof...(P) == sizeof...(A), "KIT_FN: name every parameter");
    return Fn<R, A...>(name, f, {p...});
}

/// A part of what a call returned, named after the call: `sphere_trace(...).steps`, with the
/// whole result beside it.
template <class T, class P> Called<P> part(const Called<T>& c, const P& value, const char* name) {
    return {value, c.call + " returned " + show(c.value) + "; its ." + name};
}

// --- 3. The checks ----------------------------------------------------------------------------

template <class T> const auto& value_of(const T& x) {
    if constexpr (is_called<T>::value) return x.value;
    else return x;
}
template <class T> std::string label_of(const T& x, const char* expr) {
    if constexpr (is_called<T>::value) return x.call;
    else return expr;
}
/// "<the call>: expected <what>, got <value>".
template <class T> std::string says(const T& got, const char* expr, const std::string& expected) {
    return label_of(got, expr) + ": expected " + expected + ", got " + show(value_of(got));
}

inline bool near(double got, double expected, double tol, bool relative) {
    if (std::isnan(got) || std::isnan(expected)) return false;
    if (got == expected) return true;  // also equal infinities
    double margin = relative ? tol * std::max(std::abs(got), std::abs(expected)) : tol;
    if (std::isinf(margin)) margin = 0;
    return std::abs(got - expected) <= margin;
}
template <class T, class E, class U>
std::string near_message(const T& got, const char* expr, E expected, U tol, bool relative) {
    return says(got, expr, text(expected)) + (relative ? " (relative tolerance " : " (tolerance ") +
           text(tol) + ")";
}

/// True when a and b are equal: NaN equals nothing, containers compare element by element.
template <class A, class B> bool equal(const A& a, const B& b) { return a == b; }

// --- 4. Dependent tasks -----------------------------------------------------------------------

/// "" when `call()` (a KIT_FN call of task `task`'s function, on the inputs task B's code would
/// give it) returns `expected`, or when that task is not done yet (its own tests say so); else
/// the message that sends the student to that task first.
template <class F, class E, class Same>
std::string uses_task(const char* task, F call, const E& expected, Same same) {
    try {
        auto got = call();
        if (same(got.value, expected)) return "";
        std::string name = got.call.substr(0, got.call.find('('));
        return "uses your " + name + " (" + task + "), which is wrong here: " + got.call + " = " +
               show(got.value) + ", expected " + show(expected) + " — fix " + task + " first";
    } catch (const kit::NotImplemented&) { return ""; } catch (const std::exception& e) {
        return std::string("uses your ") + task + " function, which throws here (" + e.what() +
               ") — fix " + task + " first";
    }
}
template <class F, class E> std::string uses_task(const char* task, F call, const E& expected) {
    return uses_task(task, call, expected,
                     [](const auto& a, const auto& b) { return equal(a, b); });
}

}  // namespace kit_check

// The kit's own types, printed by value.
namespace kit {
inline std::string kit_show(const Ray& r) {
    return "{origin " + kit_check::show(r.origin) + ", dir " + kit_check::show(r.dir) + "}";
}
inline std::string kit_show(StopReason r) { return stop_reason_name(r); }
inline std::string kit_show(const RayResult& r) {
    return "{t = " + kit_check::text(r.t) + ", steps = " + std::to_string(r.steps) + ", " +
           stop_reason_name(r.reason) + "}";
}
inline std::string kit_show(const Interval& r) {
    return "[" + kit_check::text(r.lo) + ", " + kit_check::text(r.hi) + "]" +
           (r.maybe_nan ? " maybe NaN" : "");
}
inline std::string kit_show(const IntervalBox& b) {
    return "{x " + kit_show(b.x) + ", y " + kit_show(b.y) + ", z " + kit_show(b.z) + "}";
}
inline std::string kit_show(Choice c) {
    return c == Choice::a ? "a" : c == Choice::b ? "b" : "both";
}
}  // namespace kit

/// A student's function with its parameters named, in the order of its declaration:
///   const auto sdBox_ = KIT_FN(lab01::sdBox, "p", "b");   CHECK_NEAR(sdBox_({3, 0, 0}, b), 2, tol)
/// (an overloaded function needs a cast: KIT_FN(static_cast<Interval (*)(Interval)>(f), ...)).
#define KIT_FN(f, ...) kit_check::fn(kit_check_name_(#f), f, __VA_ARGS__)
/// The name a student knows, without its namespace or a cast around it.
inline const char* kit_check_name_(const char* expr) {
    static std::map<std::string, std::string> names;  // keeps the c_str() alive
    std::string s = expr;
    if (s.back() == ')') s = s.substr(s.rfind('(') + 1, s.size() - s.rfind('(') - 2);
    if (s.rfind("::") != std::string::npos) s = s.substr(s.rfind("::") + 2);
    return names.emplace(s, s).first->second.c_str();
}
/// One field of a struct returned by a KIT_FN call: PART(r, steps).
#define PART(called, field) kit_check::part(called, (called).value.field, #field)

#define KIT_SAYS_(fail, cond, got, expected_text)                                                  \
    do {                                                                                           \
        if (cond) SUCCEED(#cond);                                                                  \
        else fail(kit_check::says(got, #got, expected_text));                                      \
    } while (false)
/// CHECK_SAYS(std::isnan(d.value), d, "NaN"): when the condition fails, "<call>: expected NaN,
/// got 0.5".
#define CHECK_SAYS(cond, got, expected_text) KIT_SAYS_(FAIL_CHECK, cond, got, expected_text)
#define REQUIRE_SAYS(cond, got, expected_text) KIT_SAYS_(FAIL, cond, got, expected_text)

#define KIT_CMP_(fail, got, op, words, ...)                                                        \
    do {                                                                                           \
        const auto& kit_got_ = (got);                                                              \
        const auto& kit_bound_ = (__VA_ARGS__);                                                    \
        if (kit_check::value_of(kit_got_) op kit_bound_) SUCCEED(#got " " #op " " #__VA_ARGS__);   \
        else fail(kit_check::says(kit_got_, #got, words + kit_check::show(kit_bound_)));           \
    } while (false)
// The expected value may be a braced list with its type: CHECK_EQ(s, Pairs{{0, 3}, {1, 2}}).
#define CHECK_EQ(got, ...) KIT_CMP_(FAIL_CHECK, got, ==, std::string(), __VA_ARGS__)
#define REQUIRE_EQ(got, ...) KIT_CMP_(FAIL, got, ==, std::string(), __VA_ARGS__)
#define CHECK_NE(got, ...) KIT_CMP_(FAIL_CHECK, got, !=, std::string("anything but "), __VA_ARGS__)
#define CHECK_LE(got, ...) KIT_CMP_(FAIL_CHECK, got, <=, std::string("at most "), __VA_ARGS__)
#define REQUIRE_LE(got, ...) KIT_CMP_(FAIL, got, <=, std::string("at most "), __VA_ARGS__)
#define CHECK_LT(got, ...) KIT_CMP_(FAIL_CHECK, got, <, std::string("less than "), __VA_ARGS__)
#define REQUIRE_LT(got, ...) KIT_CMP_(FAIL, got, <, std::string("less than "), __VA_ARGS__)
#define CHECK_GE(got, ...) KIT_CMP_(FAIL_CHECK, got, >=, std::string("at least "), __VA_ARGS__)
#define REQUIRE_GE(got, ...) KIT_CMP_(FAIL, got, >=, std::string("at least "), __VA_ARGS__)
#define CHECK_GT(got, ...) KIT_CMP_(FAIL_CHECK, got, >, std::string("more than "), __VA_ARGS__)
#define REQUIRE_GT(got, ...) KIT_CMP_(FAIL, got, >, std::string("more than "), __VA_ARGS__)

/// The same as CHECK_EQ, but when it fails and `blame` (a string, evaluated only then: see
/// kit_check::uses_task) is not empty, the failure is blame's instead.
#define CHECK_EQ_BLAME(got, blame, ...)                                                            \
    do {                                                                                           \
        const auto& kit_got_ = (got);                                                              \
        const auto& kit_want_ = (__VA_ARGS__);                                                     \
        if (kit_check::value_of(kit_got_) == kit_want_) SUCCEED(#got " == " #__VA_ARGS__);         \
        else {                                                                                     \
            const std::string kit_blame_ = (blame);                                                \
            FAIL_CHECK((kit_blame_.empty()                                                         \
                            ? kit_check::says(kit_got_, #got, kit_check::show(kit_want_))          \
                            : kit_check::label_of(kit_got_, #got) + " " + kit_blame_));            \
        }                                                                                          \
    } while (false)

/// CHECK_SAYS, but when it fails and `blame` (evaluated only then) is not empty, the failure is
/// blame's instead.
#define CHECK_SAYS_BLAME(cond, got, blame, expected_text)                                          \
    do {                                                                                           \
        if (cond) SUCCEED(#cond);                                                                  \
        else {                                                                                     \
            const std::string kit_blame_ = (blame);                                                \
            FAIL_CHECK((kit_blame_.empty() ? kit_check::says(got, #got, expected_text)             \
                                           : kit_check::label_of(got, #got) + " " + kit_blame_));  \
        }                                                                                          \
    } while (false)

#define CHECK_IN(got, lo, hi) KIT_IN_(FAIL_CHECK, got, lo, hi)
#define REQUIRE_IN(got, lo, hi) KIT_IN_(FAIL, got, lo, hi)
#define KIT_IN_(fail, got, lo, hi)                                                                 \
    do {                                                                                           \
        const auto& kit_got_ = (got);                                                              \
        const auto kit_v_ = kit_check::value_of(kit_got_);                                         \
        if (kit_v_ >= (lo) && kit_v_ <= (hi)) SUCCEED(#got);                                       \
        else                                                                                       \
            fail(kit_check::says(kit_got_, #got,                                                   \
                                 "within [" + kit_check::show(lo) + ", " + kit_check::show(hi) +   \
                                     "]"));                                                        \
    } while (false)

#define KIT_NEAR_(fail, got, expected, tol, relative)                                              \
    do {                                                                                           \
        const auto& kit_got_ = (got);                                                              \
        const auto kit_expected_ = (expected);                                                     \
        const auto kit_tol_ = (tol);                                                               \
        if (kit_check::near(double(kit_check::value_of(kit_got_)), double(kit_expected_),          \
                            double(kit_tol_), relative))                                           \
            SUCCEED(#got);                                                                         \
        else fail(kit_check::near_message(kit_got_, #got, kit_expected_, kit_tol_, relative));     \
    } while (false)

#define CHECK_NEAR(got, expected, tol) KIT_NEAR_(FAIL_CHECK, got, expected, tol, false)
#define REQUIRE_NEAR(got, expected, tol) KIT_NEAR_(FAIL, got, expected, tol, false)
#define CHECK_NEAR_REL(got, expected, rel) KIT_NEAR_(FAIL_CHECK, got, expected, rel, true)
#define REQUIRE_NEAR_REL(got, expected, rel) KIT_NEAR_(FAIL, got, expected, rel, true)

/// CHECK_REFUSES(opScale_({1, 0, 0}, 0.0f, sphere), std::invalid_argument): the call must throw
/// that exception; when it returns, "<call>: expected it to refuse (throw std::invalid_argument),
/// got <value>". Another exception (a task not implemented yet) ends the test.
#define CHECK_REFUSES(call, exception)                                                             \
    do {                                                                                           \
        try {                                                                                      \
            const auto& kit_got_ = (call);                                                         \
            FAIL_CHECK(kit_check::says(kit_got_, #call, "it to refuse (throw " #exception ")"));   \
        } catch (const exception&) { SUCCEED(#call " refused"); }                                  \
    } while (false)
