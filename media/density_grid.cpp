// DensityGrid: an OpenVDB float grid copied, at load and in a process of its
// own (see load), into a sparse grid of the bricks its active voxels and tiles
// touch, every inactive voxel read as 0. Trilinear interpolation of that grid
// is OpenVDB's box sampler with inactive voxels 0, and it falls to 0 one voxel
// past the active ones, where the bricks end, with no per-voxel test in the
// lookup. The grid is never written after load, so lookups are thread-safe.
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
#include "core/rgb.h"

namespace spbpm {
namespace {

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

openvdb::GridBase::Ptr gridOf(const openvdb::GridPtrVec& grids, const std::string& path, const std::string& gridName) {
    std::string namesPresent;
    for (const openvdb::GridBase::Ptr& base : grids) {
        if (base->getName() == gridName) return base;
        namesPresent += (namesPresent.empty() ? "'" : ", '") + base->getName() + "'";
    }
    throw gridError(path, gridName,
                    "the file holds no grid of that name (its grids: " + (namesPresent.empty() ? "none" : namesPresent) + ")");
}

/// OpenVDB applies its 4x4 matrices to row vectors (p' = p M, translation in the last
/// row); spbpm::Transform applies its own to column vectors (p' = M p). So M = transpose.
Transform indexToWorldOf(const openvdb::GridBase& grid, const std::string& path, const std::string& gridName) {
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

/// A value that may not stand in the grid `request` names: throws naming the voxel.
void checkValue(float v, const openvdb::Coord& ijk, const std::string& path, const DensityGrid::Request& request) {
    if (std::isfinite(v) && v >= 0 && v <= request.largest) return;
    std::ostringstream reason;
    reason << "voxel (" << ijk.x() << ", " << ijk.y() << ", " << ijk.z() << ") holds " << v << "; " << request.values;
    if (std::isinf(request.largest)) reason << " must be finite and non-negative";
    else reason << " must lie in [0, " << request.largest << "]";
    throw gridError(path, request.name, reason.str());
}

/// The boxes of the grid's active voxels: each leaf's active bounding box, and
/// each active tile (a constant over its box), every value(voxel) checked. Walked
/// in this thread: the reading process is a fork, where TBB's workers (which
/// OpenVDB's own counts and bounds would use) do not exist.
template <typename GridT, typename Value>
std::vector<SparseGrid::ActiveBox> activeBoxes(const GridT& grid, const std::string& path, const DensityGrid::Request& request,
                                               std::uint64_t& activeVoxels, Value value) {
    std::vector<SparseGrid::ActiveBox> boxes;
    auto corner = [](const openvdb::Coord& c) { return IndexCoord{c.x(), c.y(), c.z()}; };
    for (auto leaf = grid.tree().cbeginLeaf(); leaf; ++leaf) {
        if (leaf->isEmpty()) continue;
        for (auto v = leaf->cbeginValueOn(); v; ++v) checkValue(value(*v), v.getCoord(), path, request);
        openvdb::CoordBBox box;
        leaf->evalActiveBoundingBox(box, /*visitVoxels=*/true);
        boxes.push_back({corner(box.min()), corner(box.max())});
        activeVoxels += leaf->onVoxelCount();
    }
    auto tile = grid.cbeginValueOn();
    tile.setMaxDepth(GridT::ValueOnCIter::LEAF_DEPTH - 1);  // tiles only, not the leaves' voxels
    for (; tile; ++tile) {
        openvdb::CoordBBox box;
        tile.getBoundingBox(box);
        checkValue(value(*tile), box.min(), path, request);
        boxes.push_back({corner(box.min()), corner(box.max()), true, value(*tile)});
        activeVoxels += box.volume();
    }
    return boxes;
}

/// The sparse copy of value(voxel) over the grid's active voxels (inactive ones read 0).
template <typename GridT, typename Value>
SparseGrid sparseCopy(const GridT& grid, const std::vector<SparseGrid::ActiveBox>& boxes, const std::string& path,
                      const std::string& gridName, Value value) {
    auto access = grid.getConstAccessor();
    auto fill = [&](IndexCoord lower, float* values) {
        for (int z = 0; z < SparseGrid::kBrickStride; ++z)
            for (int y = 0; y < SparseGrid::kBrickStride; ++y)
                for (int x = 0; x < SparseGrid::kBrickStride; ++x, ++values) {
                    typename GridT::ValueType v{};
                    *values = access.probeValue(openvdb::Coord(lower[0] + x, lower[1] + y, lower[2] + z), v) ? value(v) : 0.0f;
                }
    };
    try {
        return SparseGrid::build(boxes, fill);
    } catch (const std::length_error& e) {
        throw gridError(path, gridName, e.what());
    }
}

/// What the reading process sends after 'G', before the sparse grid.
struct GridHeader {
    Transform::Matrix indexToWorld;
    IndexCoord lower, upper;
    std::uint64_t activeVoxels;
    std::int32_t channel;  // DensityGrid::channel()
};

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

/// Sends one grid of value(voxel): 'G', the header and the sparse grid.
template <typename GridT, typename Value>
void sendGrid(int fd, const GridT& grid, const std::string& path, const DensityGrid::Request& request, int channel, Value value) {
    GridHeader h{indexToWorldOf(grid, path, request.name).matrix(), {0, 0, 0}, {-1, -1, -1}, 0, channel};
    const std::vector<SparseGrid::ActiveBox> boxes = activeBoxes(grid, path, request, h.activeVoxels, value);
    if (!boxes.empty()) h.lower = boxes[0].lower, h.upper = boxes[0].upper;
    for (const SparseGrid::ActiveBox& box : boxes)
        for (int a = 0; a < 3; ++a)
            h.lower[a] = std::min(h.lower[a], box.lower[a]), h.upper[a] = std::max(h.upper[a], box.upper[a]);
    const SparseGrid voxels = sparseCopy(grid, boxes, path, request.name, value);
    writeAll(fd, "G", 1);
    writeAll(fd, &h, sizeof h);
    voxels.write([&](const void* data, std::size_t size) { writeAll(fd, data, size); });
}

/// Sends the grid a request names: a float grid, or a vec3 one's components
/// and their luminance where the request takes colours.
void sendRequested(int fd, const openvdb::GridPtrVec& grids, const std::string& path, const DensityGrid::Request& request) {
    const openvdb::GridBase::Ptr base = gridOf(grids, path, request.name);
    if (auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base))
        return sendGrid(fd, *grid, path, request, DensityGrid::kScalar, [](float v) { return v; });
    auto colour = openvdb::gridPtrCast<openvdb::Vec3SGrid>(base);
    if (!colour || !request.colour)
        throw gridError(path, request.name, "it holds " + base->valueType() + " values, not float" + (request.colour ? " or vec3s" : ""));
    for (int c = 0; c < 3; ++c) sendGrid(fd, *colour, path, request, c, [c](const openvdb::Vec3s& v) { return v[c]; });
    sendGrid(fd, *colour, path, request, DensityGrid::kLuminance, [](const openvdb::Vec3s& v) {
        return float(luminance(double(v[0]), double(v[1]), double(v[2])));
    });
}

/// The reading process: reads the file, then checks and sends each requested
/// grid in turn, or 'E' and the error, and exits. A fatal signal (OpenVDB 10
/// corrupts its heap on some damaged files) kills it plainly, for the parent to tell.
[[noreturn]] void readInChild(int fd, const std::string& path, const std::vector<DensityGrid::Request>& requests) {
    for (int sig : {SIGSEGV, SIGABRT, SIGBUS, SIGILL, SIGFPE}) std::signal(sig, SIG_DFL);
    // glibc's last words on a corrupt heap ("free(): invalid next size") are
    // not the user's concern: the parent's error says what happened.
    // (SPBPM_DEBUG_GRID_READER=1 keeps them, and a sanitizer's report.)
    if (!std::getenv("SPBPM_DEBUG_GRID_READER"))
        if (const int null = ::open("/dev/null", O_WRONLY); null >= 0) ::dup2(null, STDERR_FILENO);
    const std::string& first = requests.front().name;  // the grid a whole file's error is told of
    try {
        openvdb::GridPtrVecPtr grids = readGrids(path, first);
        for (const DensityGrid::Request& request : requests) sendRequested(fd, *grids, path, request);
        ::_exit(0);
    } catch (const std::exception& e) {
        std::string message = e.what();  // every error names the file
        if (message.rfind(path + ": ", 0) != 0) message = gridError(path, first, "cannot read the file: " + message).what();
        writeAll(fd, "E", 1);
        writeAll(fd, message.data(), message.size());
        ::_exit(0);
    }
}

/// The reading process and the parent's end of its pipe, closed and waited for
/// on every way out of loadAll (a reader left writing to a pipe no one reads
/// would block for ever).
struct ReadingProcess {
    pid_t pid;
    int fd;
    /// Closes the pipe (a reader still writing then fails and exits) and returns its wait status.
    int finish() {
        if (fd >= 0) ::close(fd), fd = -1;
        int status = 0;
        if (pid > 0)
            while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
            }
        pid = -1;
        return status;
    }
    ~ReadingProcess() { finish(); }
};

}  // namespace

std::unique_ptr<DensityGrid> DensityGrid::load(const std::string& path, const std::string& gridName) {
    return std::move(loadAll(path, {{gridName}}).front());
}

/// The grids are read in a child process: a damaged file that makes OpenVDB's
/// reader crash, or corrupt the heap, ends that process only, and the load
/// fails with an error naming the file, as for any other bad file.
std::vector<std::unique_ptr<DensityGrid>> DensityGrid::loadAll(const std::string& path, const std::vector<Request>& requests) {
    if (requests.empty()) return {};
    const std::string& first = requests.front().name;
    initializeOpenVdb();
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw gridError(path, first, std::string("cannot read the file: ") + std::strerror(errno));
    std::fflush(nullptr);
    const pid_t child = ::fork();
    if (child < 0) {
        ::close(fds[0]);
        ::close(fds[1]);
        throw gridError(path, first, std::string("cannot read the file: ") + std::strerror(errno));
    }
    if (child == 0) {
        ::close(fds[0]);
        readInChild(fds[1], path, requests);
    }
    ::close(fds[1]);
    ReadingProcess reader{child, fds[0]};
    std::vector<std::unique_ptr<DensityGrid>> grids;
    char kind = 0;
    std::string message;
    std::size_t answered = 0;  // the requests whose grids (or all of whose channels) have come
    while (answered < requests.size()) {
        GridHeader h{};
        if (readAll(reader.fd, &kind, 1) != 1 || kind != 'G' || readAll(reader.fd, &h, sizeof h) != sizeof h) break;
        // A float grid, or a colour request's channels 0, 1, 2 and kLuminance in turn; anything else is nonsense, told below.
        const bool first = grids.empty() || grids.back()->channel_ == kScalar || grids.back()->channel_ == kLuminance;
        const int expected = first ? (h.channel == kScalar ? kScalar : 0) : grids.back()->channel_ + 1;
        if (h.channel != expected || (h.channel != kScalar && !requests[answered].colour)) break;
        std::unique_ptr<DensityGrid> grid(new DensityGrid());
        try {
            grid->voxels_ = SparseGrid::read([&](void* data, std::size_t size) { return readAll(reader.fd, data, size); });
            grid->indexToWorld_ = Transform(h.indexToWorld);
        } catch (const std::bad_alloc&) {
            throw gridError(path, requests[answered].name, "cannot read the file: there is not the memory to hold the grid");
        } catch (const std::exception&) {  // the reader died while sending, or sent nonsense: told below
            break;
        }
        grid->lower_ = h.lower;
        grid->upper_ = h.upper;
        grid->activeVoxels_ = h.activeVoxels;
        grid->channel_ = h.channel;
        grids.push_back(std::move(grid));
        if (h.channel == kScalar || h.channel == kLuminance) ++answered;
    }
    if (kind == 'E') {
        char chunk[4096];
        for (std::size_t n; (n = readAll(reader.fd, chunk, sizeof chunk)) > 0;) message.append(chunk, n);
    }
    const int status = reader.finish();
    if (kind == 'E') throw std::runtime_error(message);
    if (answered < requests.size() || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw gridError(path, requests[answered < requests.size() ? answered : 0].name,
                        "cannot read the file: OpenVDB's reader " +
                            (WIFSIGNALED(status) ? std::string("crashed (") + strsignal(WTERMSIG(status)) + ")"
                                                 : "failed (status " + std::to_string(WEXITSTATUS(status)) + ")") +
                            " on it (corrupt?)");
    return grids;
}

/// The cells and, around them, a layer of copies of the edge cells, so that
/// interpolation holds their values out to the box's faces, where the read box ends.
std::unique_ptr<DensityGrid> DensityGrid::ofCells(IndexCoord res, const std::vector<float>& values,
                                                  const Transform& indexToWorld) {
    for (int a = 0; a < 3; ++a)
        if (res[a] <= 0) throw std::invalid_argument("a grid of cells needs at least one cell on each axis");
    if (values.size() != std::size_t(res[0]) * std::size_t(res[1]) * std::size_t(res[2]))
        throw std::invalid_argument("the values do not fill the grid of cells");
    auto clamped = [&](int i, int a) { return std::size_t(std::clamp(i, 0, res[a] - 1)); };
    auto fill = [&](IndexCoord lower, float* out) {
        for (int z = 0; z < SparseGrid::kBrickStride; ++z)
            for (int y = 0; y < SparseGrid::kBrickStride; ++y)
                for (int x = 0; x < SparseGrid::kBrickStride; ++x)
                    *out++ = values[clamped(lower[0] + x, 0) +
                                    std::size_t(res[0]) * (clamped(lower[1] + y, 1) + std::size_t(res[1]) * clamped(lower[2] + z, 2))];
    };
    std::unique_ptr<DensityGrid> grid(new DensityGrid());
    try {
        grid->voxels_ = SparseGrid::build({{{-1, -1, -1}, {res[0], res[1], res[2]}}}, fill);
    } catch (const std::length_error& e) {
        throw std::invalid_argument(std::string("a grid of cells: ") + e.what());
    }
    grid->readLower_ = Vec3(-0.5f, -0.5f, -0.5f);
    grid->readUpper_ = Vec3(float(res[0]) - 0.5f, float(res[1]) - 0.5f, float(res[2]) - 0.5f);
    grid->indexToWorld_ = indexToWorld;
    grid->upper_ = {res[0] - 1, res[1] - 1, res[2] - 1};
    grid->activeVoxels_ = values.size();
    return grid;
}

void writeDensityGrid(const std::string& path, const std::string& gridName, IndexCoord origin, IndexCoord dims,
                      const std::vector<float>& values, double voxelSize, Vec3 translation, bool keepZeros) {
    if (dims[0] < 0 || dims[1] < 0 || dims[2] < 0 ||
        values.size() != std::size_t(dims[0]) * std::size_t(dims[1]) * std::size_t(dims[2]))
        throw std::invalid_argument(path + ": the values do not fill the given dimensions");
    writeSparseDensityGrids(path, {{gridName, [&](const VoxelSetter& set) {
        std::size_t n = 0;
        for (int z = 0; z < dims[2]; ++z)
            for (int y = 0; y < dims[1]; ++y)
                for (int x = 0; x < dims[0]; ++x, ++n)
                    if (values[n] != 0 || keepZeros) set({origin[0] + x, origin[1] + y, origin[2] + z}, values[n]);
    }, voxelSize, translation}});
}

std::vector<std::uint64_t> writeSparseDensityGrids(const std::string& path, const std::vector<GridToWrite>& grids) {
    initializeOpenVdb();
    openvdb::GridCPtrVec written;
    std::vector<std::uint64_t> counts;
    for (const GridToWrite& g : grids) {
        if (!(g.voxelSize > 0 && std::isfinite(g.voxelSize)))
            throw std::invalid_argument(path + ": the voxel size must be positive");
        // World = voxelSize * index + translation.
        openvdb::math::Transform::Ptr xform = openvdb::math::Transform::createLinearTransform(g.voxelSize);
        xform->postTranslate(openvdb::Vec3d(g.translation.x, g.translation.y, g.translation.z));
        // Constant blocks of 8^3 become tiles: the same grid, a smaller file.
        auto add = [&](auto grid) {
            grid->setName(g.name);
            grid->setGridClass(openvdb::GRID_FOG_VOLUME);
            grid->setTransform(xform);
            openvdb::tools::prune(grid->tree());
            counts.push_back(grid->activeVoxelCount());
            written.push_back(grid);
        };
        if (g.generateColour) {
            auto grid = openvdb::Vec3SGrid::create(openvdb::Vec3s(0));
            auto access = grid->getAccessor();
            g.generateColour([&](IndexCoord v, Vec3 c) { access.setValue(openvdb::Coord(v[0], v[1], v[2]), openvdb::Vec3s(c.x, c.y, c.z)); });
            add(grid);
            continue;
        }
        auto grid = openvdb::FloatGrid::create(/*background=*/0.0f);
        auto access = grid->getAccessor();
        g.generate([&](IndexCoord v, float value) { access.setValue(openvdb::Coord(v[0], v[1], v[2]), value); });
        add(grid);
    }
    try {
        openvdb::io::File file(path);
        file.write(written);
        file.close();
    } catch (const openvdb::Exception& e) {
        throw std::runtime_error(path + ": cannot write the grids: " + e.what());
    }
    return counts;
}

}  // namespace spbpm
