// Gauss-Legendre quadrature: n nodes and weights on [-1, 1] that integrate
// polynomials of degree 2n - 1 exactly.
#pragma once
#include <cmath>
#include <vector>

namespace spbpm {

struct Quadrature {
    std::vector<double> nodes, weights;
};

/// The roots of the Legendre polynomial P_n, by Newton's method from the
/// Chebyshev-like first guesses cos(pi (i + 3/4) / (n + 1/2)), and their weights
/// 2 / ((1 - x^2) P_n'(x)^2).
inline Quadrature gaussLegendre(int n) {
    Quadrature q{std::vector<double>(size_t(n)), std::vector<double>(size_t(n))};
    for (int i = 0; i < n; ++i) {
        double x = std::cos(M_PI * (i + 0.75) / (n + 0.5)), derivative = 0;
        for (int step = 0; step < 100; ++step) {
            double p0 = 1, p1 = x;  // P_0, P_1, then up to P_n by Bonnet's recursion
            for (int k = 2; k <= n; ++k) {
                const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            derivative = n * (x * p1 - p0) / (x * x - 1);
            const double dx = p1 / derivative;
            x -= dx;
            if (std::abs(dx) < 1e-15) break;
        }
        q.nodes[size_t(i)] = x;
        q.weights[size_t(i)] = 2 / ((1 - x * x) * derivative * derivative);
    }
    return q;
}

}  // namespace spbpm
