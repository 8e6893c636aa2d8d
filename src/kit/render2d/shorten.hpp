// Inside the 2D renderer (kit/render2d.hpp): a tape shortened over a tile. The interval pass
// decides each min and max by the pruning rule, the compaction keeps what f still reads; the
// per-thread workspace they fill is also the leaves' (kit/render2d/renderer.cpp).
#pragma once

#include "kit/render2d.hpp"

#include <cstdint>
#include <vector>

namespace kit::render2d_detail {

using Op = Program::Op;

/// Program::value_inputs as a table: the tape walks below look it up once per instruction.
struct InputsTable {
    unsigned char n[256];
    InputsTable() {
        for (int i = 0; i < 256; ++i) n[i] = (unsigned char)Program::value_inputs(Op(i));
    }
};
inline const InputsTable inputs_table;
inline int inputs(Op op) { return inputs_table.n[static_cast<unsigned char>(op)]; }

/// One thread's buffers, kept between tiles (allocating them per tile would cost more than the
/// interval pass of a short tape).
struct Workspace {
    std::vector<Interval> range;
    std::vector<int> alias;
    std::vector<ExprTape::Instr> code;
    std::vector<int> index;
    // the leaves
    struct RegInstr {
        Op op;
        int d, a, b;
        float c;
    };
    std::vector<RegInstr> reg_code;
    std::vector<int> last_use, reg_of, free_regs;
    /// The leaves' registers, kBatch floats each, on 64-byte lines (a vector load that straddles
    /// two cache lines costs two: the leaves ran 1.5 times as long from a misaligned heap block).
    struct Registers {
        std::vector<float> storage;
        float* at = nullptr;
        size_t size = 0;
        void reserve(size_t floats) {
            if (floats <= size) return;
            storage.assign(floats + 16, 0.0f);
            const uintptr_t p = reinterpret_cast<uintptr_t>(storage.data());
            at = storage.data() + ((64 - p % 64) % 64) / sizeof(float);
            size = floats;
        }
    } regs;
    int registers = 0, result_reg = 0;
};

/// The interval pass over a tile: the range of every value, min and max decided by the rule
/// (a decided one aliases the operand it returns), arguments rewritten through the aliases.
/// Returns the range of f over the tile.
Interval interval_pass(const ExprTape& t, Interval x, Interval y, Interval z,
                       const PruneRules* rules, Workspace& w);

/// After interval_pass: the instructions f still reads, renumbered, into `out`.
void compact(const Workspace& w, size_t n, ExprTape& out, std::vector<int>& live);

}  // namespace kit::render2d_detail
