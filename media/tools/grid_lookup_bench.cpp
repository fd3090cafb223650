// spbpm-bench-grid-lookup FILE.vdb... [--lookups N] [--grid NAME]: the two ways
// to look a sparse grid up, side by side on the same points. For each file,
// the nanoseconds per trilinear lookup (one thread) of spbpm's sparse grid
// (media/sparse_grid.h, as DensityGrid::load builds it) and of OpenVDB's own
// tree through a ValueAccessor and its box sampler (tools::GridSampler), at
// uniform points of the active voxels' box and at points along random rays
// through it (the coherent order a tracker reads them in), the largest
// difference between the two (0 but for rounding where the grid's inactive
// voxels hold 0), and the memory of each (the tree's memUsage()).
#include <CLI/CLI.hpp>

#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/random.h"
#include "media/density_grid.h"

using namespace spbpm;

namespace {

/// Index points: uniform in the box, or `perRay` steps of a voxel along random rays through it.
std::vector<Vec3> pointsIn(IndexCoord lo, IndexCoord hi, int count, int perRay, uint64_t seed) {
    Rng rng(seed);
    auto uniformPoint = [&] {
        return Vec3(float(lo[0]) + float(hi[0] - lo[0] + 1) * rng.uniform(), float(lo[1]) + float(hi[1] - lo[1] + 1) * rng.uniform(),
                    float(lo[2]) + float(hi[2] - lo[2] + 1) * rng.uniform());
    };
    std::vector<Vec3> points;
    while (int(points.size()) < count) {
        const Vec3 a = uniformPoint();
        if (perRay <= 1) {
            points.push_back(a);
            continue;
        }
        const Vec3 b = uniformPoint(), d = (b - a) / std::max(1e-6f, length(b - a));
        for (int k = 0; k < perRay && int(points.size()) < count; ++k) points.push_back(a + d * float(k));
    }
    return points;
}

volatile double sink;  // the lookups' sums go here, so that no lookup is optimised away

template <typename F>
double nanosecondsPer(const std::vector<Vec3>& points, F lookup, double& sum) {
    const auto start = std::chrono::steady_clock::now();
    for (const Vec3& p : points) sum += lookup(p);
    return 1e9 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / double(points.size());
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Nanoseconds per trilinear lookup: spbpm's sparse grid against OpenVDB's tree and accessor."};
    std::vector<std::string> files;
    std::string gridName = "density";
    int lookups = 4000000;
    app.add_option("files", files, "the OpenVDB files")->required();
    app.add_option("--grid", gridName, "the float grid's name (default density)");
    app.add_option("--lookups", lookups, "lookups of each kind (default 4000000)")->check(CLI::PositiveNumber);
    CLI11_PARSE(app, argc, argv);
    openvdb::initialize();
    std::printf("%-28s %-8s %12s %12s %12s %12s %12s\n", "file", "points", "sparse ns", "openvdb ns", "difference", "sparse MiB",
                "tree MiB");
    for (const std::string& path : files) {
        try {
            const auto sparse = DensityGrid::load(path, gridName);
            openvdb::io::File file(path);
            file.open();
            const auto tree = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid(gridName));
            file.close();
            const auto accessor = tree->getConstAccessor();
            const openvdb::tools::GridSampler<openvdb::FloatGrid::ConstAccessor, openvdb::tools::BoxSampler> sampler(accessor, tree->transform());
            for (int perRay : {1, 256}) {
                const std::vector<Vec3> points = pointsIn(sparse->activeLower(), sparse->activeUpper(), lookups, perRay, 7);
                double a = 0, b = 0, worst = 0;
                const double nsSparse = nanosecondsPer(points, [&](Vec3 p) { return sparse->density(p); }, a);
                const double nsTree = nanosecondsPer(points, [&](Vec3 p) { return sampler.isSample(openvdb::Vec3d(p.x, p.y, p.z)); }, b);
                for (size_t i = 0; i < points.size(); i += 97)
                    worst = std::max(worst, double(std::abs(sparse->density(points[i]) -
                                                            sampler.isSample(openvdb::Vec3d(points[i].x, points[i].y, points[i].z)))));
                std::printf("%-28s %-8s %12.1f %12.1f %12.2e %12.1f %12.1f\n", path.substr(path.rfind('/') + 1).c_str(),
                            perRay == 1 ? "uniform" : "rays", nsSparse, nsTree, worst, double(sparse->voxels().bytes()) / (1 << 20),
                            double(tree->memUsage()) / (1 << 20));
                sink = a + b;
            }
        } catch (const std::exception& e) {
            std::fprintf(stderr, "spbpm-bench-grid-lookup: %s\n", e.what());
            return 1;
        }
    }
    return 0;
}
