// A scene with every node kind once, as scene-file text: the scene_file and glsl tests share it.
#pragma once

namespace kit_test {

inline constexpr const char* kEveryKind = R"(
    union {
      sphere 1.5
      box 0.5 1 0.25
      torus 1 0.3
      cylinder 0.5 1.5
      plane 0 1 0 2
      intersection { box 1 1 1 sphere 1.2 }
      subtraction { box 1 1 1 sphere 1.2 }
      smooth_union 0.4 { sphere 1 translate 1 0 0 { sphere 0.5 } }
      translate 1 -2 3 { torus 1 0.2 }
      rotate 0 0 1 30 { box 0.2 1 0.3 }
      scale 2 { sphere 0.5 cylinder 0.1 2 }
      repeat 2 3 4 { sphere 0.25 }
    }
)";

}  // namespace kit_test
