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
    static constexpr int kSamples = 512;  ///< the figures' image is kSamples x kSamples
    static constexpr int kLevels = 6;     ///< level 6: tiles of 8 x 8 pixels (at 512)
    int n = kSamples;                     ///< this view's image is n x n
    std::string name;
    kit::ExprTape tape;
    StudentRules student = student_rules();
    std::vector<kit::Tile2D> engine, yours;  ///< every tile of levels 0..kLevels
    kit::Render2D reference;                 ///< the whole program at every pixel (with the field)
    long yours_wrong = 0;                    ///< pixels where your rule's render differs (bitwise)
    kit::Image wrong;                        ///< 1 at those pixels
    /// Everything at n x n pixels (the window's coarse passes are smaller); the renders and the
    /// quadtrees run in parallel_tiles, so a background job of it is cancellable.
    ProsperoView(const kit::Expression& e, std::string name, int n = kSamples);
    ProsperoView(const kit::ExprTape& tape, std::string name, int n = kSamples);
    /// The figure of one level: the field with the level's tiles, yours, the engine's; `summary`
    /// receives the HUD's account.
    kit::Canvas figure(int level, std::string* summary = nullptr) const;

    /// One level as the window shows it: the field with the engine's tiles, the program length
    /// per tile (engine's, yours), where the two disagree (|length difference|, red: wrong
    /// pixels), and the counts.
    struct Level {
        kit::Image field, engine, yours, difference;
        long undecided = 0, inside = 0, outside = 0, disagree = 0;
        double engine_mean = 0, yours_mean = 0;
        int engine_max = 0, yours_max = 0, most_disagree = 0;
    };
    Level level(int level) const;
    /// The tile of `tiles` that level `level` shows at pixel (x, y), or nullptr.
    static const kit::Tile2D* tile_at(const std::vector<kit::Tile2D>& tiles, int level, int x,
                                      int y);
};

}  // namespace lab06
