// The cost curve: the fit of error = c t^-b to a render's history, and the
// table of what each accuracy took or would take.
#include <catch2/catch.hpp>
#include <cmath>
#include "output/cost_curve.h"

using namespace spbpm;

namespace {

std::vector<HistoryPoint> historyOf(double c, double b, double seconds, double firstEstimate) {
    std::vector<HistoryPoint> h;
    for (double t = 1; t <= seconds; t += 1) {
        HistoryPoint p;
        p.seconds = t;
        p.estimatedError = t < firstEstimate ? INFINITY : c * std::pow(t, -b);
        h.push_back(p);
    }
    return h;
}

}  // namespace

TEST_CASE("cost curve: the fit recovers c and b, and reads back the time of an accuracy", "[accuracy]") {
    auto h = historyOf(0.4, 0.5, 100, 5);
    auto curve = fitCostCurve(h);
    REQUIRE(curve);
    CHECK(curve->c == Approx(0.4).epsilon(1e-6));
    CHECK(curve->b == Approx(0.5).epsilon(1e-6));
    CHECK(curve->secondsFor(0.02) == Approx(400).epsilon(1e-6));  // (0.4 / 0.02)^2
}

TEST_CASE("cost curve: measured where the estimate crossed an accuracy, from the fit otherwise", "[accuracy]") {
    auto h = historyOf(0.4, 0.5, 100, 5);  // 0.179 at 5 s, 0.04 at 100 s
    auto table = costTable(h, fitCostCurve(h), {0.2, 0.1, 0.05, 0.01});
    CHECK((table[0].known && !table[0].measured));  // below 0.2 from the first estimate on
    CHECK(table[0].seconds == Approx(4).epsilon(1e-6));
    CHECK((table[1].measured && table[1].seconds == 16));  // 0.4 / sqrt(16) = 0.1
    CHECK((table[2].measured && table[2].seconds == 64));
    CHECK((table[3].known && !table[3].measured));
    CHECK(table[3].seconds == Approx(1600).epsilon(1e-6));
    CHECK(costPlotSvg(h, fitCostCurve(h), table, 0.05).find("<svg") == 0);
}

TEST_CASE("cost curve: no fit from too little history or an error that does not fall", "[accuracy]") {
    CHECK(!fitCostCurve({}));
    CHECK(!fitCostCurve(historyOf(0.4, 0.5, 2, 0)));
    auto flat = historyOf(0.1, 0, 50, 0);
    CHECK(!fitCostCurve(flat));
    auto table = costTable(flat, std::nullopt, {0.01});
    CHECK(!table[0].known);
}
