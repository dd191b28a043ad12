#pragma once
// Means and standard errors of correlated time series by block averaging (docs/fields.md):
// the series is cut into n_blocks consecutive blocks of equal length (the first samples
// that do not fill a block are dropped), each block is averaged, and the standard error is
// that of the mean of the block averages, sqrt(var(blocks) / n_blocks).  Blocks much longer
// than the correlation time make the block means independent.
#include <cstddef>
#include <vector>

namespace gs::fields {

struct BlockEstimate {
    double mean = 0;
    double standard_error = 0; // NaN with fewer than two blocks
    int blocks = 0;
};

// Mean of x over the used samples and its block standard error.  Throws
// std::invalid_argument for n_blocks < 1.  An empty series gives mean NaN.
BlockEstimate block_average(const std::vector<double>& x, int n_blocks);
// Ratio estimator sum(num) / sum(den) with the block standard error of the block ratios.
BlockEstimate block_ratio(const std::vector<double>& num, const std::vector<double>& den,
                          int n_blocks);
// Element-wise mean and standard error of per-block values (blocks[b][k]): a profile from
// independent blocks.  Returns the standard errors; NaN with fewer than two blocks.
std::vector<double> standard_error_over_blocks(const std::vector<std::vector<double>>& blocks);

// Flyvbjerg-Petersen blocking: the standard error of the mean of x estimated after
// 0, 1, 2, ... pairwise halvings (level k: blocks of 2^k samples), down to 4 blocks.  It
// grows with k until the blocks are longer than the correlation time and then plateaus.
std::vector<double> blocking_standard_errors(const std::vector<double>& x);

} // namespace gs::fields
