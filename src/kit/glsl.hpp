// A scene as a GLSL fragment shader: the kit's sphere tracer, camera and shading written out with
// the scene's SDF, for Shadertoy (mainImage) or a desktop #version 330 program, to see it on a GPU.
#pragma once

#include "kit/scene.hpp"
#include "kit/trace.hpp"

#include <string>

namespace kit {

enum class GlslTarget {
    shadertoy,  ///< mainImage(out vec4, in vec2) with iResolution: paste into shadertoy.com
    desktop,    ///< #version 330 core, uniform vec2 resolution, uniform int mode, out vec4
};

struct GlslOptions {
    GlslTarget target = GlslTarget::shadertoy;
    TraceSettings trace;  ///< epsilon, t_max, max_steps (the light is the scene's)
};

/// The complete fragment shader of `scene`: the primitives and operators it uses (IQ names),
/// its SDF node by node as kit::Program evaluates it, the kit's march, normals and shading.
/// The desktop target's uniform `mode` = 1 writes (steps, depth, kit::StopReason, 1) instead.
std::string export_glsl(const Scene& scene, const GlslOptions& options = {});

/// Shadertoy code made a stand-alone GLSL ES 3.00 fragment shader: Shadertoy's prologue (version,
/// precision, iResolution) and a main() calling mainImage, as shadertoy.com adds them.
std::string shadertoy_standalone(const std::string& shadertoy_code);

/// A GLSL float literal that reads back as exactly `x`: the shortest %g form that does (at most
/// %.9g), always with a decimal point ("0.35", "1.0", "1.0e-07").
/// Throws std::invalid_argument for infinity and NaN, which GLSL has no literal for.
std::string glsl_float(float x);

/// The target a file name asks for: desktop for *.frag, *.fs and *.fsh, Shadertoy otherwise.
GlslTarget glsl_target_for_path(const std::string& path);

/// Writes export_glsl(scene) for the target of the path; a path that cannot be written is a
/// std::runtime_error naming it and the reason.
void write_glsl(const Scene& scene, const std::string& path);

}  // namespace kit
