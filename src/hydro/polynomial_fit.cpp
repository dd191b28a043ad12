#include "hydro/polynomial_fit.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

namespace gs::hydro {

std::vector<int> ParityPolynomial::powers() const {
    std::vector<int> p;
    for (int k = parity == Parity::even ? 0 : 1; k <= max_degree; k += 2)
        p.push_back(k);
    return p;
}

double ParityPolynomial::operator()(double y) const {
    // Horner in y^2: f = y^first * sum_k c_k (y^2)^k
    const double y2 = y * y;
    double s = 0.0;
    for (auto it = coefficients.rbegin(); it != coefficients.rend(); ++it)
        s = s * y2 + *it;
    return parity == Parity::even ? s : s * y;
}

PolynomialFitResult fit_parity_polynomial(const std::vector<double>& y,
                                          const std::vector<double>& f, Parity parity,
                                          int max_degree, double scale) {
    if (y.size() != f.size()) throw std::invalid_argument("polynomial fit: y and f differ in size");
    if (max_degree < 0 || (max_degree % 2 == 0) != (parity == Parity::even))
        throw std::invalid_argument("polynomial fit: max_degree has the wrong parity");
    if (!(scale > 0.0)) throw std::invalid_argument("polynomial fit: scale must be positive");
    ParityPolynomial poly;
    poly.parity = parity;
    poly.max_degree = max_degree;
    const auto powers = poly.powers();
    const int m = static_cast<int>(powers.size());
    const int n = static_cast<int>(y.size());
    if (n < m) throw std::invalid_argument("polynomial fit: fewer points than coefficients");
    Eigen::MatrixXd a(n, m);
    Eigen::VectorXd b(n);
    for (int i = 0; i < n; ++i) {
        const double s = y[i] / scale;
        for (int k = 0; k < m; ++k)
            a(i, k) = std::pow(s, powers[k]);
        b(i) = f[i];
    }
    const Eigen::VectorXd c = a.colPivHouseholderQr().solve(b);
    poly.coefficients.resize(m);
    for (int k = 0; k < m; ++k)
        poly.coefficients[k] = c(k) / std::pow(scale, powers[k]);
    PolynomialFitResult r;
    r.polynomial = poly;
    r.points = n;
    double ss = 0.0;
    for (int i = 0; i < n; ++i) {
        const double d = f[i] - poly(y[i]);
        ss += d * d;
    }
    r.rms_residual = std::sqrt(ss / n);
    return r;
}

} // namespace gs::hydro
