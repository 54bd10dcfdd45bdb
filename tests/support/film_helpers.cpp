#include "support/film_helpers.h"

#include <cmath>

#include "viscache/render/progressive.h"

namespace viscache::test {

Film renderPasses(Integrator& integrator, int width, int height, int spp, uint64_t seed,
                  const PixelFilter& filter, FilterSampling sampling) {
    Film film(width, height, filter, sampling);
    ProgressiveSettings ps;
    ps.maxPasses = spp;
    ps.seed = seed;
    ps.showProgress = false;
    renderProgressive(integrator, film, ps);
    return film;
}

double rmseBetween(const Film& a, const Film& b) {
    double s = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x)
            for (int k = 0; k < 3; ++k) s += sqr(a.pixel(x, y)[k] - b.pixel(x, y)[k]);
    return std::sqrt(s / (3.0 * a.width() * a.height()));
}

Color meanOf(const Film& film) {
    Color m;
    for (int y = 0; y < film.height(); ++y)
        for (int x = 0; x < film.width(); ++x) m += film.pixel(x, y);
    return m / float(film.width() * film.height());
}

}  // namespace viscache::test
