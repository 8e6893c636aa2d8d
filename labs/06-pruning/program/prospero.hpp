// Lab 06 — the Prospero view: the 2D renderer's quadtree (kit/render2d) over the text of a .vm
// expression (the Prospero challenge: 7,866 instructions), each tile coloured by the length of
// the program shortened over it, one level per keypress; your pruning rule (lab06.t3) beside
// the engine's, its render checked bit for bit against the whole program.
#pragma once

#include "views.hpp"

#include "kit/render2d.hpp"

#include <string>
#include <vector>

namespace lab06 {

struct ProsperoView {
    static constexpr int kSamples = 512;  ///< the image is kSamples x kSamples
    static constexpr int kLevels = 6;     ///< level 6: tiles of 8 x 8 pixels
    std::string name;
    kit::ExprTape tape;
    StudentRules student = student_rules();
    std::vector<kit::Tile2D> engine, yours;  ///< every tile of levels 0..kLevels
    kit::Render2D reference;                 ///< the whole program at every pixel (with the field)
    long yours_wrong = 0;                    ///< pixels where your rule's render differs (bitwise)
    kit::Image wrong;                        ///< 1 at those pixels
    ProsperoView(const kit::Expression& e, std::string name);
    /// The figure of one level: the field with the level's tiles, yours, the engine's; `summary`
    /// receives the HUD's account.
    kit::Canvas figure(int level, std::string* summary = nullptr) const;
};

}  // namespace lab06
