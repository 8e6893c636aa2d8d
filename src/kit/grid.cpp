// Raw grid files (.f32/.f64, little-endian int32 sizes then values, x fastest) and images
// read as 2D fields. Every error names the file and says what is wrong with it.
#include "kit/grid.hpp"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace kit {

namespace {

std::runtime_error file_error(const std::string& verb, const std::string& path,
                              const std::string& what) {
    return std::runtime_error("cannot " + verb + " '" + path + "': " + what);
}

/// Bytes per value from the extension: 4 for .f32, 8 for .f64.
size_t value_bytes(const std::string& verb, const std::string& path) {
    const std::string ext = std::filesystem::path(path).extension().string();
    if (ext == ".f32") return 4;
    if (ext == ".f64") return 8;
    throw file_error(verb, path, "expected a .f32 or .f64 file name");
}

template <class T> T from_le(const unsigned char* bytes) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, bytes, sizeof(T));
    if constexpr (std::endian::native == std::endian::big)
        for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
}

template <class T> void put_le(std::vector<unsigned char>& out, T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if constexpr (std::endian::native == std::endian::big)
        for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    out.insert(out.end(), b, b + sizeof(T));
}

std::string dims_text(const std::vector<int>& n) {
    std::string s;
    for (int v : n) s += (s.empty() ? "" : "x") + std::to_string(v);
    return s;
}

/// A file descriptor closed on every way out.
struct File {
    int fd = -1;
    ~File() {
        if (fd >= 0) close(fd);
    }
};

}  // namespace

template <class T> std::vector<T> reserved_values(size_t count) {
    std::vector<T> values;
    values.reserve(count);
    const size_t bytes = count * sizeof(T);
    if (bytes < (4u << 20)) return values;  // small: the faults cost nothing
    const uintptr_t p = reinterpret_cast<uintptr_t>(values.data()), huge = 2u << 20,
                    a = (p + huge - 1) & ~(huge - 1), e = (p + bytes) & ~(huge - 1);
#ifdef MADV_HUGEPAGE
    if (e > a) madvise(reinterpret_cast<void*>(a), e - a, MADV_HUGEPAGE);
#endif
#ifdef MADV_POPULATE_WRITE  // Linux 5.14: fault every page in with one call
    const uintptr_t page = uintptr_t(sysconf(_SC_PAGESIZE)), s = p & ~(page - 1),
                    f = (p + bytes + page - 1) & ~(page - 1);
    madvise(reinterpret_cast<void*>(s), f - s, MADV_POPULATE_WRITE);
#endif
    (void)a, (void)e;
    return values;  // hints only: where the kernel says no, the pages fault in as written
}
template std::vector<float> reserved_values<float>(size_t);
template std::vector<double> reserved_values<double>(size_t);

namespace {

/// The file's header sizes (into n) and its values as T, after checking everything: the file
/// is opened, the header checked against its size, then the values read and converted in one
/// pass.
template <class T> std::vector<T> read_raw(const std::string& path, std::vector<int>& n) {
    const size_t vb = value_bytes("read", path);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw file_error("read", path, "no such file");
    File m;
    m.fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
    struct stat st {};
    if (m.fd < 0 || fstat(m.fd, &st) != 0)
        throw file_error("read", path,
                         std::string("the file cannot be opened: ") + std::strerror(errno));
    const unsigned long long size = (unsigned long long)st.st_size;
    const size_t dims = n.size(), header = 4 * dims;
    unsigned char head[12] = {};
    const ssize_t got = pread(m.fd, head, size_t(std::min<unsigned long long>(size, 12)), 0);
    if (got < 0)
        throw file_error("read", path, std::string("reading failed: ") + std::strerror(errno));
    if (size < header)
        throw file_error("read", path,
                         "file has " + std::to_string(size) + " bytes, too short for the " +
                             std::to_string(header) + "-byte header");
    const char* axis[] = {"nx", "ny", "nz"};
    unsigned long long count = 1;
    bool huge = false;  // three int32 sizes can overflow 64 bits; such a file cannot exist anyway
    for (size_t i = 0; i < dims; ++i) {
        n[i] = from_le<std::int32_t>(head + 4 * i);
        if (n[i] <= 0)
            throw file_error("read", path,
                             "header says " + std::string(axis[i]) + "=" + std::to_string(n[i]) +
                                 " (expected positive sizes)");
        huge = huge || count > (1ull << 60) / (unsigned long long)n[i] / vb;
        count *= (unsigned long long)n[i];
    }
    const unsigned long long need = header + count * vb;
    if (huge || size != need) {
        std::string hint;  // a 3D file read as 2D, or the other way round: say what it looks like
        const long long nz = dims == 2 && size >= 12 ? from_le<std::int32_t>(head + 8) : 0;
        if (dims == 2 && !huge && nz > 0 && count <= size &&
            size - 12 == count * (unsigned long long)nz * vb)
            hint = " (it looks like a 3D grid " + dims_text(n) + "x" + std::to_string(nz) +
                   ": read it with read_grid3)";
        if (dims == 3 && (unsigned long long)n[0] * n[1] <= size &&
            size == 8 + (unsigned long long)n[0] * n[1] * vb)
            hint = " (it looks like a 2D grid " + dims_text({n[0], n[1]}) +
                   ": read it with read_grid2)";
        throw file_error("read", path,
                         "file has " + std::to_string(size) + " bytes but the header " +
                             dims_text(n) + " needs " +
                             (huge ? "more than 2^60" : std::to_string(need)) + hint);
    }
    // One pass from the page cache: the values come in blocks small enough to stay in the
    // cache (one bulk read each) and are converted from there into the grid's own memory, so
    // nothing is written twice and nothing is zeroed first.
    std::vector<T> values = reserved_values<T>(count);
    // 256 KiB a block: in the cache, and few enough calls (measured against 64 KiB to 2 MiB on
    // 8 MB and 64 MB grids: 64 KiB took 1.5 times as long on the small one). The buffer is the
    // thread's, kept from read to read: one this large, allocated for each read, would be
    // mapped anew and faulted in every time.
    const size_t block = (256u << 10) / vb;
    thread_local std::vector<double> f64;
    thread_local std::vector<float> f32;
    if (vb == 8 && f64.size() < block) f64.resize(block);
    if (vb == 4 && f32.size() < block) f32.resize(block);
    unsigned long long at = header;
    while (values.size() < count) {
        const size_t want = std::min<size_t>(block, count - values.size()) * vb;
        unsigned char* into = vb == 8 ? reinterpret_cast<unsigned char*>(f64.data())
                                      : reinterpret_cast<unsigned char*>(f32.data());
        size_t got = 0;
        while (got < want) {
            const ssize_t k = pread(m.fd, into + got, want - got, off_t(at + got));
            if (k < 0 && errno == EINTR) continue;
            if (k < 0)
                throw file_error("read", path,
                                 std::string("reading failed: ") + std::strerror(errno));
            if (k == 0)
                throw file_error("read", path,
                                 "the file became shorter while it was read (" +
                                     std::to_string(at + got) + " of " + std::to_string(need) +
                                     " bytes)");
            got += size_t(k);
        }
        at += want;
        const size_t k = want / vb;
        if constexpr (std::endian::native == std::endian::big)
            for (size_t i = 0; i < k; ++i)
                vb == 8 ? void(f64[i] = from_le<double>(into + 8 * i))
                        : void(f32[i] = from_le<float>(into + 4 * i));
        if (vb == 8) values.insert(values.end(), f64.data(), f64.data() + k);
        else values.insert(values.end(), f32.data(), f32.data() + k);
    }
    return values;  // as they are: NaN and Inf included
}

template <class T>
void write_raw(const std::string& path, const std::vector<int>& n, const std::vector<T>& values) {
    const size_t vb = value_bytes("write", path);
    unsigned long long count = 1;
    for (int v : n) {
        if (v <= 0)
            throw file_error("write", path, "grid size " + dims_text(n) + " is not positive");
        count *= (unsigned long long)v;
    }
    if (count != values.size())
        throw file_error("write", path,
                         "grid " + dims_text(n) + " needs " + std::to_string(count) +
                             " values, it has " + std::to_string(values.size()));
    std::vector<unsigned char> bytes;
    bytes.reserve(4 * n.size() + count * vb);
    for (int v : n) put_le<std::int32_t>(bytes, v);
    for (T v : values) vb == 4 ? put_le<float>(bytes, float(v)) : put_le<double>(bytes, double(v));
    std::ofstream out(path, std::ios::binary);
    if (!out) throw file_error("write", path, std::strerror(errno));
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    out.close();
    if (!out) throw file_error("write", path, "writing failed (disk full?)");
}

}  // namespace

Grid2 read_grid2(const std::string& path) {
    std::vector<int> n(2);
    Grid2 g;
    g.values = read_raw<double>(path, n);
    g.nx = n[0];
    g.ny = n[1];
    return g;
}

void write_grid2(const std::string& path, const Grid2& g) {
    write_raw(path, {g.nx, g.ny}, g.values);
}

Grid3 read_grid3(const std::string& path) {
    std::vector<int> n(3);
    Grid3 g;
    g.values = read_raw<float>(path, n);
    g.nx = n[0];
    g.ny = n[1];
    g.nz = n[2];
    return g;
}

void write_grid3(const std::string& path, const Grid3& g) {
    write_raw(path, {g.nx, g.ny, g.nz}, g.values);
}

Grid2 grid_from_image(const std::string& path) {
    const Image img = read_image(path);
    Grid2 g;
    g.nx = img.width;
    g.ny = img.height;
    g.values.resize(size_t(g.nx) * g.ny);
    for (int iy = 0; iy < g.ny; ++iy)
        for (int ix = 0; ix < g.nx; ++ix)
            g.at(ix, iy) = img.channels >= 3
                               ? 0.2126 * img.at(ix, iy, 0) + 0.7152 * img.at(ix, iy, 1) +
                                     0.0722 * img.at(ix, iy, 2)
                               : double(img.at(ix, iy, 0));
    return g;
}

}  // namespace kit
