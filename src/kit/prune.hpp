// Pruning a compiled scene over a box: the branches of min/max (union, intersection, subtraction,
// smooth union) that cannot win anywhere in the box are dropped, giving a shorter program (a Tape).
#pragma once

#include "kit/interval.hpp"
#include "kit/scene.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace kit {

/// A program as a list of instructions in Program's form (registers as the Program numbers
/// them), evaluated in order; its distance is register `result` (-1: no surface, +infinity).
struct Tape {
    std::vector<Program::Instr> code;
    int result = -1;
    int size() const { return int(code.size()); }
    float eval(vec3 p) const;  ///< as Program::eval, instruction by instruction
};

/// The whole program as a tape.
Tape tape_of(const Program& program);

/// What pruning decided for one min/max instruction over a box.
enum class Choice { both, a, b };
/// The pruning rule for min(a, b) (glm's min: b < a ? b : a) over ranges a and b: `a` when
/// b < a can never hold, `b` when it always holds, `both` otherwise or when a range may be NaN.
Choice prune_min(Interval a, Interval b);
/// The same for max(a, b) (glm's max: a < b ? b : a).
Choice prune_max(Interval a, Interval b);

/// The rules pruning decides with, each replaceable (Lab 06 plugs in the student's); an empty
/// function is the engine's: primitive_bound (kit/interval.hpp), prune_min, prune_max.
struct PruneRules {
    /// The range of a primitive instruction (sphere, box, torus, cylinder, plane) over the box
    /// of the point it reads.
    std::function<Interval(const Program::Instr& primitive, const IntervalBox& p)> primitive;
    std::function<Choice(Interval a, Interval b)> min, max;
    /// The interval pass itself, in place of eval_intervals (same arguments; it is given
    /// `primitive`, possibly empty). Lab 06 plugs in one made of the student's operators.
    std::function<void(const std::vector<Program::Instr>& code, const IntervalBox& box,
                       std::vector<Interval>& values, std::vector<IntervalBox>& points,
                       const PrimitiveBoundFn* primitive)>
        intervals;
};

/// `tape` over `box`: the result is the same float at every point of the box (bit for bit), but
/// branches that cannot win there are gone and so is what only they used (a min's operand goes
/// when its rule says so, or when its range lies above every value where it could still matter).
/// Pruning a pruned tape over a smaller box shortens it further (nested tiles). `range`, when
/// given, receives the range of the result over the box.
Tape prune(const Tape& tape, const IntervalBox& box, Interval* range = nullptr);
/// The same with other rules (slower: a call per rule). Wrong rules give wrong tapes.
Tape prune(const Tape& tape, const IntervalBox& box, const PruneRules& rules,
           Interval* range = nullptr);

/// An instruction of an expression tape (kit/render2d.hpp's ExprTape): instruction k writes
/// value k from earlier values a and b (Program::value_inputs of them) or the constant c.
struct ExprInstr {
    Program::Op op;  ///< var_x, var_y, var_z, constant, arithmetic, min or max
    int a, b;
    float c;
};

/// How many boxes prune_boxes takes at once: the tiles of a 4 x 4 split.
constexpr int kPruneBoxes = 16;
/// What a min or max decided over each of the boxes: bit i of `a` where it returns its operand a
/// in box i, of `b` where it returns b (neither: both can win there; both: only its sign is
/// asked, and that is known there: -1 for a min, +1 for a max, in place of the instruction).
struct BoxChoice {
    std::uint16_t a, b;
};

/// Sixteen boxes at once (the tiles of a split; unused ones may repeat another): the range of
/// every value of an expression tape over each, with the min/max rules (`rules` or the engine's)
/// deciding per box. A min or max decided in box i takes the range of the operand it returns
/// there. `choice[k]` receives instruction k's decisions (none for other instructions),
/// `result[i]` the range of the tape's value (its last instruction) over box i. The same
/// ranges, bit for bit, as the operations of kit/interval.hpp one box at a time.
/// `sign` (when given, with the engine's rules): 1 for each instruction only the sign of whose
/// value is asked (whether it is < 0; see kit/render2d.hpp). A min or max so marked is decided
/// by the sign too: min(a, b) < 0 exactly when a < 0 or b < 0, so where a range is below 0 the
/// min is known (the constant -1), and where a is never below 0 it is b as far as the sign goes;
/// max(a, b) < 0 when both are, so where one is never below 0 the max is +1, and where a is
/// always below 0 it is b. Neither operand may be NaN there. The ranges are then of values with
/// the same sign as the tape's, not the same floats.
void prune_boxes(const ExprInstr* code, size_t n, const Interval (&x)[kPruneBoxes],
                 const Interval (&y)[kPruneBoxes], Interval z, const PruneRules* rules,
                 BoxChoice* choice, Interval (&result)[kPruneBoxes],
                 const std::uint8_t* sign = nullptr);
/// For tests: prune_boxes with its kernel compiled for `target` ("avx512f", "avx2" or
/// "baseline"); false, doing nothing, when this machine cannot run it.
bool prune_boxes_on(const std::string& target, const ExprInstr* code, size_t n,
                    const Interval (&x)[kPruneBoxes], const Interval (&y)[kPruneBoxes], Interval z,
                    const PruneRules* rules, BoxChoice* choice, Interval (&result)[kPruneBoxes],
                    const std::uint8_t* sign = nullptr);

}  // namespace kit
