// DensityGrid: an OpenVDB float grid copied, at load and in a process of its
// own (see load), into a dense array over its
// active voxels' bounding box padded by one voxel of zeros on every side. Trilinear
// interpolation of that array is OpenVDB's box sampler with every inactive voxel
// read as 0, and it falls to 0 across the padding, so the density is zero outside
// the active voxels with no per-voxel test in the lookup. The array is never
// written after load, so lookups are thread-safe.
#include "media/density_grid.h"

#include <openvdb/io/File.h>
#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Prune.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cmath>
#include <cstring>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace spbpm {
namespace {

/// The most voxels the padded dense copy may hold (1 GiB of floats).
constexpr std::int64_t kMaxDenseVoxels = std::int64_t(1) << 28;

void initializeOpenVdb() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

std::runtime_error gridError(const std::string& path, const std::string& gridName, const std::string& reason) {
    return std::runtime_error(path + ": grid '" + gridName + "': " + reason);
}

/// Reads the file's grids whole (no delayed loading) from a stream that throws on a
/// short read: io::File would seek past a grid's data and read a truncated last
/// grid without complaint.
openvdb::GridPtrVecPtr readGrids(const std::string& path, const std::string& gridName) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw gridError(path, gridName, "no such file");
    if (!std::filesystem::is_regular_file(path, ec)) throw gridError(path, gridName, "not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw gridError(path, gridName, "cannot open the file");
    try {
        in.exceptions(std::ios::failbit | std::ios::badbit);
        openvdb::io::Stream stream(in, /*delayLoad=*/false);
        return stream.getGrids();
    } catch (const std::ios_base::failure&) {
        throw gridError(path, gridName, "cannot read the file: it ends too soon (truncated?)");
    } catch (const std::bad_alloc&) {  // a corrupt size asks for petabytes
        throw gridError(path, gridName, "cannot read the file: it asks for more memory than there is (corrupt?)");
    } catch (const std::exception& e) {  // openvdb::Exception, or a corrupt size
        throw gridError(path, gridName, std::string("cannot read the file: ") + e.what());
    }
}

openvdb::FloatGrid::Ptr readFloatGrid(const std::string& path, const std::string& gridName) {
    openvdb::GridPtrVecPtr grids = readGrids(path, gridName);
    std::string namesPresent;
    for (const openvdb::GridBase::Ptr& base : *grids) {
        if (base->getName() != gridName) {
            namesPresent += (namesPresent.empty() ? "'" : ", '") + base->getName() + "'";
            continue;
        }
        auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
        if (!grid) throw gridError(path, gridName, "it holds " + base->valueType() + " values, not float");
        return grid;
    }
    throw gridError(path, gridName,
                    "the file holds no grid of that name (its grids: " + (namesPresent.empty() ? "none" : namesPresent) + ")");
}

/// OpenVDB applies its 4x4 matrices to row vectors (p' = p M, translation in the last
/// row); spbpm::Transform applies its own to column vectors (p' = M p). So M = transpose.
Transform indexToWorldOf(const openvdb::FloatGrid& grid, const std::string& path, const std::string& gridName) {
    const openvdb::math::Transform& xform = grid.transform();
    if (!xform.isLinear())
        throw gridError(path, gridName, "its index-to-world transform (" + xform.mapType() + ") is not affine");
    openvdb::Mat4d m = xform.baseMap()->getAffineMap()->getMat4();
    Transform::Matrix rows{};
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) rows[r][c] = m(c, r);
    try {
        return Transform(rows);
    } catch (const std::invalid_argument&) {
        throw gridError(path, gridName, "its index-to-world transform is singular");
    }
}

/// A value that may not stand in a density grid: throws naming the voxel.
void checkDensity(float v, const openvdb::Coord& ijk, const std::string& path, const std::string& gridName) {
    if (std::isfinite(v) && v >= 0) return;
    std::ostringstream reason;
    reason << "voxel (" << ijk.x() << ", " << ijk.y() << ", " << ijk.z() << ") holds " << v
           << "; densities must be finite and non-negative";
    throw gridError(path, gridName, reason.str());
}

/// values[x + dims[0] * (y + dims[1] * z)] is the density at index origin + (x, y, z);
/// the box is the active bounding box grown by one voxel on every side, and every
/// entry that is not an active voxel is 0 (so the outermost layer is all 0).
struct DenseVoxels {
    IndexCoord origin{};
    std::array<std::int64_t, 3> dims{};
    std::vector<float> values;
    /// The density is read where origin + [from, to) holds the point on every axis, and
    /// is zero elsewhere; to <= dims - 1, so that both corners i and i + 1 are in the array.
    std::array<float, 3> from{}, to{};

    /// Reads the whole array but its last layer: an OpenVDB grid's, zero at the padding.
    void readEverywhere() {
        for (int a = 0; a < 3; ++a) to[a] = float(dims[a] - 1);
    }

    std::int64_t offset(std::int64_t x, std::int64_t y, std::int64_t z) const {
        return x + dims[0] * (y + dims[1] * z);
    }

    /// The dense copy of `grid`'s active voxels over `active`, their bounding box.
    static std::unique_ptr<DenseVoxels> copy(const openvdb::FloatGrid& grid, const openvdb::CoordBBox& active,
                                             const std::string& path, const std::string& gridName) {
        auto impl = std::make_unique<DenseVoxels>();
        if (active.empty()) return impl;
        std::int64_t count = 1;
        bool tooMany = false;
        for (int a = 0; a < 3; ++a) {
            impl->origin[a] = active.min()[a] - 1;
            impl->dims[a] = std::int64_t(active.max()[a]) - active.min()[a] + 3;
            tooMany |= impl->dims[a] > kMaxDenseVoxels / count;  // (so that the product cannot overflow)
            if (!tooMany) count *= impl->dims[a];
        }
        if (tooMany || count > kMaxDenseVoxels) {
            std::ostringstream reason;
            reason << "its active voxels' bounding box, padded by one voxel, spans " << impl->dims[0] << " x "
                   << impl->dims[1] << " x " << impl->dims[2] << " voxels: more than 2^28, the most spbpm holds";
            throw gridError(path, gridName, reason.str());
        }
        impl->values.assign(std::size_t(count), 0.0f);
        const openvdb::Coord origin(impl->origin[0], impl->origin[1], impl->origin[2]);
        // Active voxels and active tiles alike: each covers the voxels of its bounding box.
        for (auto it = grid.cbeginValueOn(); it; ++it) {
            openvdb::CoordBBox box;
            it.getBoundingBox(box);
            const float v = *it;
            checkDensity(v, box.min(), path, gridName);
            const openvdb::Coord lo = box.min() - origin, hi = box.max() - origin;
            for (int z = lo.z(); z <= hi.z(); ++z)
                for (int y = lo.y(); y <= hi.y(); ++y)
                    for (int x = lo.x(); x <= hi.x(); ++x) impl->values[std::size_t(impl->offset(x, y, z))] = v;
        }
        return impl;
    }
};

}  // namespace

struct DensityGrid::Impl : DenseVoxels {};

DensityGrid::DensityGrid(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DensityGrid::~DensityGrid() = default;

namespace {

/// What the reading process sends after 'G': the grid's frame, then its dense values.
struct GridHeader {
    Transform::Matrix indexToWorld;
    IndexCoord origin, lower, upper;
    std::int64_t dims[3];
};

/// The bounding box of the active voxels and tiles, walked in this thread:
/// the reading process is a fork, where TBB's workers (which OpenVDB's
/// evalActiveVoxelBoundingBox would use) do not exist.
openvdb::CoordBBox activeBoundingBox(const openvdb::FloatGrid& grid) {
    openvdb::CoordBBox all;
    for (auto it = grid.cbeginValueOn(); it; ++it) {
        openvdb::CoordBBox box;
        it.getBoundingBox(box);
        all.expand(box);
    }
    return all;
}

void writeAll(int fd, const void* data, std::size_t size) {
    const char* p = static_cast<const char*>(data);
    while (size > 0) {
        const ssize_t n = ::write(fd, p, size);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) ::_exit(3);  // the parent is gone
        p += n;
        size -= std::size_t(n);
    }
}

/// Reads up to size bytes; returns how many (fewer only at the end of the stream).
std::size_t readAll(int fd, void* data, std::size_t size) {
    char* p = static_cast<char*>(data);
    std::size_t got = 0;
    while (got < size) {
        const ssize_t n = ::read(fd, p + got, size - got);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        got += std::size_t(n);
    }
    return got;
}

/// The reading process: reads and checks the grid, sends 'G', the header and
/// the values, or 'E' and the error, and exits. A fatal signal (OpenVDB 10
/// corrupts its heap on some damaged files) kills it plainly, for the parent to tell.
[[noreturn]] void readInChild(int fd, const std::string& path, const std::string& gridName) {
    for (int sig : {SIGSEGV, SIGABRT, SIGBUS, SIGILL, SIGFPE}) std::signal(sig, SIG_DFL);
    // glibc's last words on a corrupt heap ("free(): invalid next size") are
    // not the user's concern: the parent's error says what happened.
    // (SPBPM_DEBUG_GRID_READER=1 keeps them, and a sanitizer's report.)
    if (!std::getenv("SPBPM_DEBUG_GRID_READER"))
        if (const int null = ::open("/dev/null", O_WRONLY); null >= 0) ::dup2(null, STDERR_FILENO);
    try {
        openvdb::FloatGrid::Ptr grid = readFloatGrid(path, gridName);
        GridHeader h{indexToWorldOf(*grid, path, gridName).matrix(), {}, {0, 0, 0}, {-1, -1, -1}, {}};
        const openvdb::CoordBBox active = activeBoundingBox(*grid);
        const auto impl = DenseVoxels::copy(*grid, active, path, gridName);
        if (!active.empty()) {
            h.lower = {active.min().x(), active.min().y(), active.min().z()};
            h.upper = {active.max().x(), active.max().y(), active.max().z()};
        }
        h.origin = impl->origin;
        for (int a = 0; a < 3; ++a) h.dims[a] = impl->dims[a];
        writeAll(fd, "G", 1);
        writeAll(fd, &h, sizeof h);
        writeAll(fd, impl->values.data(), impl->values.size() * sizeof(float));
        ::_exit(0);
    } catch (const std::exception& e) {
        std::string message = e.what();  // every error names the file
        if (message.rfind(path + ": ", 0) != 0) message = gridError(path, gridName, "cannot read the file: " + message).what();
        writeAll(fd, "E", 1);
        writeAll(fd, message.data(), message.size());
        ::_exit(0);
    }
}

}  // namespace

/// The grid is read in a child process: a damaged file that makes OpenVDB's
/// reader crash, or corrupt the heap, ends that process only, and the load
/// fails with an error naming the file, as for any other bad file.
std::unique_ptr<DensityGrid> DensityGrid::load(const std::string& path, const std::string& gridName) {
    initializeOpenVdb();
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw gridError(path, gridName, std::string("cannot read the file: ") + std::strerror(errno));
    std::fflush(nullptr);
    const pid_t child = ::fork();
    if (child < 0) {
        ::close(fds[0]);
        ::close(fds[1]);
        throw gridError(path, gridName, std::string("cannot read the file: ") + std::strerror(errno));
    }
    if (child == 0) {
        ::close(fds[0]);
        readInChild(fds[1], path, gridName);
    }
    ::close(fds[1]);
    char kind = 0;
    GridHeader h{};
    auto impl = std::make_unique<Impl>();
    std::string message;
    bool complete = false;
    if (readAll(fds[0], &kind, 1) == 1 && kind == 'G' && readAll(fds[0], &h, sizeof h) == sizeof h) {
        impl->origin = h.origin;
        std::size_t count = 1;
        for (int a = 0; a < 3; ++a) count *= std::size_t(impl->dims[a] = h.dims[a]);
        impl->values.resize(count);  // 0 for a grid with no active voxel (its dims are 0)
        const std::size_t bytes = impl->values.size() * sizeof(float);
        complete = readAll(fds[0], impl->values.data(), bytes) == bytes;
        impl->readEverywhere();
    } else if (kind == 'E') {
        char chunk[4096];
        for (std::size_t n; (n = readAll(fds[0], chunk, sizeof chunk)) > 0;) message.append(chunk, n);
    }
    ::close(fds[0]);
    int status = 0;
    while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
    }
    if (kind == 'E') throw std::runtime_error(message);
    if (!complete || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw gridError(path, gridName,
                        "cannot read the file: OpenVDB's reader " +
                            (WIFSIGNALED(status) ? std::string("crashed (") + strsignal(WTERMSIG(status)) + ")"
                                                 : "failed (status " + std::to_string(WEXITSTATUS(status)) + ")") +
                            " on it (corrupt?)");
    std::unique_ptr<DensityGrid> result(new DensityGrid(std::move(impl)));
    result->indexToWorld_ = Transform(h.indexToWorld);
    result->lower_ = h.lower;
    result->upper_ = h.upper;
    return result;
}

/// The padding holds copies of the edge cells, so that interpolation holds
/// their values out to the box's faces, where the read range ends.
std::unique_ptr<DensityGrid> DensityGrid::ofCells(IndexCoord res, const std::vector<float>& values,
                                                  const Transform& indexToWorld) {
    auto impl = std::make_unique<Impl>();
    std::size_t count = 1;
    for (int a = 0; a < 3; ++a) {
        if (res[a] <= 0) throw std::invalid_argument("a grid of cells needs at least one cell on each axis");
        impl->origin[a] = -1;
        impl->dims[a] = res[a] + 2;
        impl->from[a] = 0.5f;
        impl->to[a] = float(res[a]) + 0.5f;
        count *= std::size_t(impl->dims[a]);
    }
    if (values.size() != std::size_t(res[0]) * std::size_t(res[1]) * std::size_t(res[2]))
        throw std::invalid_argument("the values do not fill the grid of cells");
    impl->values.resize(count);
    auto clamped = [&](std::int64_t i, int a) { return std::clamp<std::int64_t>(i - 1, 0, res[a] - 1); };
    for (std::int64_t z = 0; z < impl->dims[2]; ++z)
        for (std::int64_t y = 0; y < impl->dims[1]; ++y)
            for (std::int64_t x = 0; x < impl->dims[0]; ++x)
                impl->values[std::size_t(impl->offset(x, y, z))] =
                    values[std::size_t(clamped(x, 0) + res[0] * (clamped(y, 1) + res[1] * clamped(z, 2)))];
    std::unique_ptr<DensityGrid> grid(new DensityGrid(std::move(impl)));
    grid->indexToWorld_ = indexToWorld;
    grid->lower_ = {0, 0, 0};
    grid->upper_ = {res[0] - 1, res[1] - 1, res[2] - 1};
    return grid;
}

/// With i = floor(x) and f = x - i on each axis,
/// density = sum over the 8 corners c in {0,1}^3 of v[i + c] * prod_a (c_a ? f_a : 1 - f_a).
float DensityGrid::density(Vec3 indexPoint) const {
    const Impl& g = *impl_;
    float x = indexPoint.x - float(g.origin[0]);
    float y = indexPoint.y - float(g.origin[1]);
    float z = indexPoint.z - float(g.origin[2]);
    // Outside the read range the density is 0 (written so that NaN also fails).
    if (!(x >= g.from[0] && y >= g.from[1] && z >= g.from[2] && x < g.to[0] && y < g.to[1] && z < g.to[2])) return 0;
    std::int64_t i = std::int64_t(x), j = std::int64_t(y), k = std::int64_t(z);
    float fx = x - float(i), fy = y - float(j), fz = z - float(k);
    const float* v = g.values.data() + g.offset(i, j, k);
    const std::int64_t sy = g.dims[0], sz = g.dims[0] * g.dims[1];
    auto lerp = [](float a, float b, float t) { return a + t * (b - a); };
    float v00 = lerp(v[0], v[1], fx), v10 = lerp(v[sy], v[sy + 1], fx);
    float v01 = lerp(v[sz], v[sz + 1], fx), v11 = lerp(v[sz + sy], v[sz + sy + 1], fx);
    return lerp(lerp(v00, v10, fy), lerp(v01, v11, fy), fz);
}

/// Inactive voxels hold 0 in the dense copy and active ones are >= 0, so the largest
/// entry over the box is the largest active value, or 0 where none is active.
float DensityGrid::maxValue(IndexCoord lo, IndexCoord hi) const {
    const Impl& g = *impl_;
    std::array<std::int64_t, 3> from{}, to{};
    for (int a = 0; a < 3; ++a) {
        from[a] = std::max<std::int64_t>(lo[a], lower_[a]) - g.origin[a];
        to[a] = std::min<std::int64_t>(hi[a], upper_[a]) - g.origin[a];
        if (from[a] > to[a]) return 0;
    }
    float result = 0;
    for (std::int64_t z = from[2]; z <= to[2]; ++z)
        for (std::int64_t y = from[1]; y <= to[1]; ++y) {
            const float* row = g.values.data() + g.offset(0, y, z);
            result = std::max(result, *std::max_element(row + from[0], row + to[0] + 1));
        }
    return result;
}

void writeDensityGrid(const std::string& path, const std::string& gridName, IndexCoord origin, IndexCoord dims,
                      const std::vector<float>& values, double voxelSize, Vec3 translation, bool keepZeros) {
    if (dims[0] < 0 || dims[1] < 0 || dims[2] < 0 ||
        values.size() != std::size_t(dims[0]) * std::size_t(dims[1]) * std::size_t(dims[2]))
        throw std::invalid_argument(path + ": the values do not fill the given dimensions");
    if (!(voxelSize > 0 && std::isfinite(voxelSize)))
        throw std::invalid_argument(path + ": the voxel size must be positive");
    initializeOpenVdb();
    auto grid = openvdb::FloatGrid::create(/*background=*/0.0f);
    grid->setName(gridName);
    grid->setGridClass(openvdb::GRID_FOG_VOLUME);
    // World = voxelSize * index + translation.
    openvdb::math::Transform::Ptr xform = openvdb::math::Transform::createLinearTransform(voxelSize);
    xform->postTranslate(openvdb::Vec3d(translation.x, translation.y, translation.z));
    grid->setTransform(xform);
    auto access = grid->getAccessor();
    std::size_t n = 0;
    for (int z = 0; z < dims[2]; ++z)
        for (int y = 0; y < dims[1]; ++y)
            for (int x = 0; x < dims[0]; ++x, ++n)
                if (values[n] != 0 || keepZeros)
                    access.setValue(openvdb::Coord(origin[0] + x, origin[1] + y, origin[2] + z), values[n]);
    // Constant blocks of 8^3 become tiles: the same grid, a smaller file.
    openvdb::tools::prune(grid->tree());
    try {
        openvdb::io::File file(path);
        file.write(openvdb::GridCPtrVec{grid});
        file.close();
    } catch (const openvdb::Exception& e) {
        throw std::runtime_error(path + ": cannot write the grid '" + gridName + "': " + e.what());
    }
}

}  // namespace spbpm
