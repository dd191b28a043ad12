#include "fields/block_average.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace gs::fields {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Mean and standard error of the mean of independent values.
BlockEstimate mean_and_error(const std::vector<double>& v) {
    BlockEstimate e;
    e.blocks = static_cast<int>(v.size());
    if (v.empty()) {
        e.mean = e.standard_error = kNaN;
        return e;
    }
    double s = 0;
    for (double x : v)
        s += x;
    e.mean = s / static_cast<double>(v.size());
    if (v.size() < 2) {
        e.standard_error = kNaN;
        return e;
    }
    double q = 0;
    for (double x : v)
        q += (x - e.mean) * (x - e.mean);
    const double nb = static_cast<double>(v.size());
    e.standard_error = std::sqrt(q / (nb - 1) / nb);
    return e;
}
} // namespace

BlockEstimate block_average(const std::vector<double>& x, int n_blocks) {
    if (n_blocks < 1) throw std::invalid_argument("block_average: n_blocks must be >= 1");
    const std::size_t nb = std::min<std::size_t>(static_cast<std::size_t>(n_blocks), x.size());
    if (nb == 0) return mean_and_error({});
    const std::size_t len = x.size() / nb, skip = x.size() - nb * len;
    std::vector<double> means(nb, 0.0);
    for (std::size_t b = 0; b < nb; ++b) {
        for (std::size_t k = 0; k < len; ++k)
            means[b] += x[skip + b * len + k];
        means[b] /= static_cast<double>(len);
    }
    return mean_and_error(means);
}

BlockEstimate block_ratio(const std::vector<double>& num, const std::vector<double>& den,
                          int n_blocks) {
    if (n_blocks < 1) throw std::invalid_argument("block_ratio: n_blocks must be >= 1");
    if (num.size() != den.size()) throw std::invalid_argument("block_ratio: sizes differ");
    const std::size_t nb = std::min<std::size_t>(static_cast<std::size_t>(n_blocks), num.size());
    if (nb == 0) return mean_and_error({});
    const std::size_t len = num.size() / nb, skip = num.size() - nb * len;
    std::vector<double> ratios;
    double sn = 0, sd = 0;
    for (std::size_t b = 0; b < nb; ++b) {
        double bn = 0, bd = 0;
        for (std::size_t k = 0; k < len; ++k) {
            bn += num[skip + b * len + k];
            bd += den[skip + b * len + k];
        }
        sn += bn;
        sd += bd;
        if (bd > 0) ratios.push_back(bn / bd);
    }
    auto e = mean_and_error(ratios);
    e.mean = sd > 0 ? sn / sd : kNaN;
    return e;
}

std::vector<double> standard_error_over_blocks(const std::vector<std::vector<double>>& blocks) {
    if (blocks.empty()) return {};
    const std::size_t n = blocks[0].size();
    std::vector<double> se(n, kNaN);
    std::vector<double> v(blocks.size());
    for (std::size_t k = 0; k < n; ++k) {
        for (std::size_t b = 0; b < blocks.size(); ++b)
            v[b] = blocks[b][k];
        se[k] = mean_and_error(v).standard_error;
    }
    return se;
}

std::vector<double> blocking_standard_errors(const std::vector<double>& x) {
    std::vector<double> out, cur = x;
    while (cur.size() >= 4) {
        out.push_back(mean_and_error(cur).standard_error);
        std::vector<double> next(cur.size() / 2);
        for (std::size_t k = 0; k < next.size(); ++k)
            next[k] = 0.5 * (cur[2 * k] + cur[2 * k + 1]);
        cur.swap(next);
    }
    return out;
}

} // namespace gs::fields
