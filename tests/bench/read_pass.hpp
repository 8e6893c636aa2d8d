// Reading a raw grid against one pass over the same values in memory (lab04_bench, lab05_bench).
//
// "One pass in memory" reads every value of the grid already in memory and writes it, as the
// grid's own type, into a new grid allocated the way read_grid2/3 allocate theirs
// (kit::reserved_values): what a read must do at least once its bytes are in the page cache.
// The same pass into a buffer already written (no new memory at all) is printed beside it: new
// memory must be faulted in and zeroed by the kernel, which no new grid avoids.
#pragma once

#include "kit/grid.hpp"
#include "kit/measure.hpp"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

struct ReadAgainstPass {
    kit::Timing read, pass, warm;  // the read; one pass into a new grid; into a written buffer
    double ratio() const { return read.median_s / pass.median_s; }
    double ratio_min() const { return read.min_s / pass.min_s; }
};

/// Times `read_into(values)` (which replaces `values` with the file's) and the two passes, and
/// prints them on stderr with their ratios (medians and minima of the repeats).
template <class T, class Read> ReadAgainstPass
read_against_pass(const std::string& name, std::vector<T>& values, const Read& read_into) {
    ReadAgainstPass r;
    r.read = kit::time_runs([&] { read_into(values); }, 5, 15, 1.0);
    std::vector<T> copy, warm(values.size());
    r.pass = kit::time_runs(
        [&] {
            copy = kit::reserved_values<T>(values.size());
            copy.insert(copy.end(), values.begin(), values.end());
        },
        5, 15, 1.0);
    r.warm =
        kit::time_runs([&] { std::copy(values.begin(), values.end(), warm.begin()); }, 5, 15, 1.0);
    const bool same = copy == values;  // the pass did the whole work
    std::fprintf(stderr,
                 "   %s: read %.4f s (min %.4f); one pass in memory into a new grid %.4f s (min "
                 "%.4f): read / pass = %.2f (min / min %.2f); into a written buffer %.4f s (min "
                 "%.4f): read / that = %.2f%s\n",
                 name.c_str(), r.read.median_s, r.read.min_s, r.pass.median_s, r.pass.min_s,
                 r.ratio(), r.ratio_min(), r.warm.median_s, r.warm.min_s,
                 r.read.median_s / r.warm.median_s, same ? "" : " (THE PASS DIFFERS)");
    return r;
}

/// The sentence that says what the pass is, printed once under the table.
inline const char* read_pass_note() {
    return "(read / pass: the read's time over one pass in memory that reads every value and "
           "writes it into a new grid allocated as the reader allocates; \"a written buffer\": the "
           "same pass into memory already faulted in, which no new grid can have; median and "
           "minimum of the repeats)\n";
}
