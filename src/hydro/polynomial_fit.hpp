#pragma once
// Least-squares fits of profiles by polynomials of one parity (Section IV.C, Fig. 5 caption):
// even powers y^0, y^2, ..., y^6 for nu and theta, odd powers y^1, y^3, y^5 for u_x and u_y.
// The normal equations are avoided: the fit is a column-pivoted QR solve (Eigen) in the scaled
// variable s = y / scale (|s| <= 1 over the channel), converted back to powers of y.
#include <vector>

namespace gs::hydro {

enum class Parity { even, odd };

struct ParityPolynomial {
    Parity parity = Parity::even;
    int max_degree = 0;
    // coefficients[k] multiplies y^(first + 2k), first = 0 (even) or 1 (odd).
    std::vector<double> coefficients;
    std::vector<int> powers() const;
    double operator()(double y) const;
};

struct PolynomialFitResult {
    ParityPolynomial polynomial;
    double rms_residual = 0.0; // sqrt(mean((f - fit)^2)) over the data points
    int points = 0;
};

// Fits f(y) by the parity polynomial up to max_degree (inclusive).  scale (> 0) only
// conditions the solve (typically Delta/2).  Throws std::invalid_argument on bad sizes, a
// max_degree of the wrong parity, or fewer points than coefficients.
PolynomialFitResult fit_parity_polynomial(const std::vector<double>& y,
                                          const std::vector<double>& f, Parity parity,
                                          int max_degree, double scale);

} // namespace gs::hydro
