// Scalar fields sampled on a grid, and their raw files: little-endian int32 nx, ny[, nz], then
// the values (x fastest) as float32 (.f32) or float64 (.f64). Any image is also a 2D field.
#pragma once

#include "kit/image.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace kit {

/// A 2D field: value(ix, iy) = values[iy * nx + ix], sampled at the grid corners.
struct Grid2 {
    int nx = 0, ny = 0;
    std::vector<double> values;
    double at(int ix, int iy) const { return values[size_t(iy) * nx + ix]; }
    double& at(int ix, int iy) { return values[size_t(iy) * nx + ix]; }
};

/// A 3D field: value(ix, iy, iz) = values[(iz * ny + iy) * nx + ix].
struct Grid3 {
    int nx = 0, ny = 0, nz = 0;
    std::vector<float> values;
    float at(int ix, int iy, int iz) const { return values[(size_t(iz) * ny + iy) * nx + ix]; }
};

/// Reads a .f32/.f64 2D raw grid. Throws std::runtime_error naming the file and what is wrong
/// (missing, truncated, bad header, size not matching the header).
Grid2 read_grid2(const std::string& path);
void write_grid2(const std::string& path, const Grid2& g);  ///< .f32 or .f64 by extension
Grid3 read_grid3(const std::string& path);
void write_grid3(const std::string& path, const Grid3& g);
/// An empty vector with room for `count` values whose memory is already faulted in (in huge
/// pages where the kernel gives them): a new grid's page faults, not the copy of its values, are
/// most of the time of reading a large file. read_grid2/3 fill their grids in one.
template <class T> std::vector<T> reserved_values(size_t count);
/// Any image OpenImageIO reads, as a 2D field (channel 0, or luminance of RGB), row 0 = iy 0.
Grid2 grid_from_image(const std::string& path);

}  // namespace kit
