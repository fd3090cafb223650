#include "film/film_accumulator.h"
#include <algorithm>
#include <atomic>
#include <stdexcept>

namespace spbpm {

namespace {

std::atomic<uint64_t> nextFilmId{1};

}  // namespace

FilmAccumulator::FilmAccumulator(int width, int height, BiasWeight biasWeight, IterationSlice slice)
    : id_(nextFilmId.fetch_add(1, std::memory_order_relaxed)), biasWeight_(std::move(biasWeight)), slice_(slice),
      sums_(width, height) {}

/// w_i, computed once per thread and iteration: every pixel of an iteration has the same.
double FilmAccumulator::weightOf(int64_t iteration) const {
    if (!biasWeight_) return 0;
    thread_local uint64_t film = 0;
    thread_local int64_t cached = -1;
    thread_local double w = 0;
    if (film != id_ || cached != iteration) {
        film = id_;
        cached = iteration;
        w = biasWeight_(iteration);
    }
    return w;
}

void FilmAccumulator::add(size_t pixel, int64_t iteration, const ComponentRgb& value) {
    for (int c = 0; c < kLightComponents; ++c) sums_.pixels[pixel][size_t(c)].add(value.c[size_t(c)]);
    FilmSums::Bucket& b = sums_.buckets[pixel * kBuckets + size_t(slice_.local(iteration) % kBuckets)];
    const double y = luminance(value.total());
    b.y += y;
    b.wy += weightOf(iteration) * y;
}

void FilmAccumulator::completeIterations(int64_t n) {
    for (int64_t i = sums_.iterations; i < sums_.iterations + n; ++i) {
        FilmSums::BucketWeights& b = sums_.weights[size_t(i % kBuckets)];
        const double w = biasWeight_ ? biasWeight_(slice_.global(i)) : 0;
        b.n += 1;
        b.w += w;
        b.w2 += w * w;
    }
    sums_.iterations += n;
}

void FilmAccumulator::merge(const FilmAccumulator& other) {
    for (size_t i = 0; i < sums_.pixels.size(); ++i)
        for (int c = 0; c < kLightComponents; ++c) sums_.pixels[i][size_t(c)].add(other.sums_.pixels[i][size_t(c)]);
    for (size_t i = 0; i < sums_.buckets.size(); ++i) {
        sums_.buckets[i].y += other.sums_.buckets[i].y;
        sums_.buckets[i].wy += other.sums_.buckets[i].wy;
    }
}

void FilmAccumulator::combine(const FilmAccumulator& task) {
    merge(task);
    for (int b = 0; b < kBuckets; ++b) {
        FilmSums::BucketWeights& mine = sums_.weights[size_t(b)];
        const FilmSums::BucketWeights& theirs = task.sums_.weights[size_t(b)];
        mine.n += theirs.n;
        mine.w += theirs.w;
        mine.w2 += theirs.w2;
    }
    sums_.iterations += task.sums_.iterations;
}

void FilmAccumulator::clear() { sums_ = FilmSums(sums_.width, sums_.height); }

void FilmAccumulator::restore(FilmSums sums) {
    if (sums.pixels.size() != sums_.pixels.size() || sums.buckets.size() != sums_.buckets.size())
        throw std::invalid_argument("FilmAccumulator::restore: sums of another size");
    sums_ = std::move(sums);
}

FloatImage FilmAccumulator::image() const {
    FloatImage img(sums_.width, sums_.height);
    const double inv = sums_.iterations > 0 ? 1.0 / double(sums_.iterations) : 0.0;
    for (size_t i = 0; i < sums_.pixels.size(); ++i) {
        RgbSum total;
        for (const RgbSum& c : sums_.pixels[i]) total.add(c);
        img.pixels[i] = total.scaled(inv);
    }
    return img;
}

FloatImage FilmAccumulator::componentImage(LightComponent component) const {
    FloatImage img(sums_.width, sums_.height);
    const double inv = sums_.iterations > 0 ? 1.0 / double(sums_.iterations) : 0.0;
    for (size_t i = 0; i < sums_.pixels.size(); ++i) img.pixels[i] = sums_.pixels[i][size_t(component)].scaled(inv);
    return img;
}

}  // namespace spbpm
