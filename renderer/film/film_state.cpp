#include "film/film_state.h"
#include <istream>
#include <ostream>
#include <stdexcept>

namespace spbpm {
namespace {

template <typename T>
void writeArray(std::ostream& out, const T* data, size_t count) {
    out.write(reinterpret_cast<const char*>(data), std::streamsize(sizeof(T) * count));
}

template <typename T>
void readArray(std::istream& in, T* data, size_t count) {
    if (!in.read(reinterpret_cast<char*>(data), std::streamsize(sizeof(T) * count)))
        throw std::runtime_error("the film's state is cut short");
}

}  // namespace

void writeFilmState(std::ostream& out, const FilmAccumulator& film) {
    const FilmSums& s = film.sums();
    const int64_t header[3] = {s.width, s.height, s.iterations};
    writeArray(out, header, 3);
    writeArray(out, s.weights.data(), s.weights.size());
    writeArray(out, s.pixels.data(), s.pixels.size());
    writeArray(out, s.buckets.data(), s.buckets.size());
}

void readFilmState(std::istream& in, FilmAccumulator& film) {
    int64_t header[3];
    readArray(in, header, 3);
    const FilmSums& current = film.sums();
    if (header[0] != current.width || header[1] != current.height)
        throw std::runtime_error("the film's state is " + std::to_string(header[0]) + "x" + std::to_string(header[1]) +
                                 ", the film " + std::to_string(current.width) + "x" + std::to_string(current.height));
    FilmSums s(current.width, current.height);
    readArray(in, s.weights.data(), s.weights.size());
    readArray(in, s.pixels.data(), s.pixels.size());
    readArray(in, s.buckets.data(), s.buckets.size());
    s.iterations = header[2];
    film.restore(std::move(s));
}

}  // namespace spbpm
