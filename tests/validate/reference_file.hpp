#pragma once
// Reference data of the validate tier (data/validate/*.json): mean +- error comparisons with
// the two-sample Student t test at the 0.1 % level (the rule of analysis/validate_paper_run.py).
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace gs::test {

struct SampleStats {
    double mean = 0, sd = 0;
    int n = 0;
    double se() const { return n > 0 ? sd / std::sqrt(double(n)) : 0.0; }
};

inline SampleStats sample_stats(const std::vector<double>& v) {
    SampleStats s;
    s.n = static_cast<int>(v.size());
    for (double x : v)
        s.mean += x / s.n;
    double q = 0;
    for (double x : v)
        q += (x - s.mean) * (x - s.mean);
    s.sd = s.n > 1 ? std::sqrt(q / (s.n - 1)) : 0.0;
    return s;
}

// Two-sided 99.9 % quantile of Student's t (table values).
inline double t_quantile_9995(int dof) {
    static const std::map<int, double> t = {{1, 636.6},  {2, 31.60},  {3, 12.92},  {4, 8.610},
                                            {5, 6.869},  {6, 5.959},  {7, 5.408},  {8, 5.041},
                                            {9, 4.781},  {10, 4.587}, {12, 4.318}, {14, 4.140},
                                            {16, 4.015}, {20, 3.850}, {30, 3.646}};
    if (dof <= 0) return INFINITY;
    if (dof > 30) return 3.291;
    return std::prev(t.upper_bound(dof))->second;
}

// Half-width of the band for mean_a - mean_b (pooled variance).
inline double difference_tolerance(const SampleStats& a, const SampleStats& b) {
    const int dof = a.n + b.n - 2;
    if (dof <= 0) return INFINITY;
    const double pooled =
        std::sqrt(((a.n - 1) * a.sd * a.sd + (b.n - 1) * b.sd * b.sd) / double(dof));
    return t_quantile_9995(dof) * pooled * std::sqrt(1.0 / a.n + 1.0 / b.n);
}

inline nlohmann::json read_json_file(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return nlohmann::json::parse(ss.str());
}

} // namespace gs::test
