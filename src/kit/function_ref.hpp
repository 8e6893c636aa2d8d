// FunctionRef<R(A...)>: a non-owning reference to any callable (a lambda, a std::function, a
// compiled Program), for functions that take "any SDF" without being templates: the engine's
// reference code behind them is compiled once, in the reference part (src/kit/reference/).
// Like a reference, it must not outlive the callable it refers to (pass it down, never store it).
#pragma once

#include "kit/math.hpp"

#include <functional>
#include <memory>
#include <type_traits>
#include <utility>

namespace kit {

template <class Signature> class FunctionRef;

template <class R, class... Args> class FunctionRef<R(Args...)> {
public:
    template <class F, class = std::enable_if_t<!std::is_same_v<std::decay_t<F>, FunctionRef> &&
                                                std::is_invocable_r_v<R, const F&, Args...>>>
    FunctionRef(const F& f) noexcept  // NOLINT: converts implicitly, as a const F& would bind
        : object_(static_cast<const void*>(std::addressof(f))),
          call_([](const void* o, Args... a) -> R {
              return std::invoke(*static_cast<const F*>(o), std::forward<Args>(a)...);
          }) {}

    R operator()(Args... a) const { return call_(object_, std::forward<Args>(a)...); }

private:
    const void* object_;
    R (*call_)(const void*, Args...);
};

/// Any distance field of a point, in float.
using SdfRef = FunctionRef<float(vec3)>;
/// Any distance field of a point, in double.
using SdfRefD = FunctionRef<double(dvec3)>;

}  // namespace kit
