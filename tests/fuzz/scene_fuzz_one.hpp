// One input of the scene-parser fuzzer, shared by the libFuzzer target (scene_fuzz.cpp, clang)
// and the kit test that replays the committed corpus (tests/kit/scene_fuzz_corpus_test.cpp, g++).
// A file either parses or is refused with a SceneError at file:line:col; what parses goes
// through everything that walks a scene tree (compiler, node-by-node evaluator, intervals,
// GLSL export, the writer) and must read back to the same text.
#pragma once

#include "kit/glsl.hpp"
#include "kit/interval.hpp"
#include "kit/scene_bounds.hpp"
#include "kit/scene_file.hpp"

#include <string>

namespace kit {

/// "" when the input was handled (parsed and walked, or refused with a SceneError); otherwise
/// what went wrong. Exceptions other than SceneError, and crashes, are the fuzzer's finds.
inline std::string fuzz_one_scene(const std::string& text) {
    Scene s;
    try {
        s = parse_scene(text, "fuzz.scene");
    } catch (const SceneError& e) {
        const std::string what = e.what();
        if (what.rfind("fuzz.scene:", 0) != 0) return "a SceneError without the file name: " + what;
        return "";
    }
    const Program program(s.root);
    for (vec3 p : {vec3(0.0f), vec3(0.3f, -0.7f, 1.9f), vec3(1e6f, -3.0f, 2.0f)}) {
        (void)program.eval(p);
        (void)eval_tree(s.root, p, engine_ops());
        // The program a tracer steps by: never more than the field outside, the same sign.
        const float f = program.eval(p), m = program.marching().eval(p);
        if (p.x < 1e5f && f == f && m == m && (f >= 0.0f ? !(m >= 0.0f && m <= f) : !(m < 0.0f)))
            return "the marching program says " + std::to_string(m) + " where the field is " +
                   std::to_string(f);
    }
    if (scene_bounds(s.root).markdown().empty()) return "scene_bounds wrote nothing";
    (void)eval_interval(program, IntervalBox::of(vec3(-1.0f, -2.0f, 0.0f), vec3(1.0f, 0.5f, 3.0f)));
    if (export_glsl(s).empty()) return "export_glsl wrote nothing";
    const std::string once = scene_to_text(s);
    try {
        const std::string twice = scene_to_text(parse_scene(once, "written.scene"));
        if (twice != once)
            return "scene_to_text does not read back to the same text:\n" + once + "\n---\n" +
                   twice;
    } catch (const SceneError& e) {
        return std::string("scene_to_text wrote a scene that does not parse: ") + e.what() + "\n" +
               once;
    }
    return "";
}

}  // namespace kit
