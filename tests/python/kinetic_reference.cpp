// The kinetic library's values printed from C++ (%.17g), for test_kinetic.py to compare with the
// Python module's vectorised functions on the same arrays: every closure family, both forms of
// the dissipation.  Usage: kinetic_reference > values.json
#include "kinetic/closures.hpp"
#include "kinetic/homogeneous_states.hpp"
#include "kinetic/jenkins_richman.hpp"
#include "kinetic/yoon_jenkins.hpp"

#include <cstdio>
#include <functional>
#include <string>
#include <vector>

using namespace gs::kinetic;

int main() {
    std::vector<double> nu;
    for (int k = 0; k < 60; ++k)
        nu.push_back(0.005 + k * (0.79 - 0.005) / 59);
    const double e = 0.798, theta = 1.3, div_u = 0.02, theta0 = 2.0;
    std::printf("{\"nu\": [");
    for (std::size_t k = 0; k < nu.size(); ++k)
        std::printf("%s%.17g", k ? ", " : "", nu[k]);
    std::printf("], \"e\": %.17g, \"theta\": %.17g, \"div_u\": %.17g, \"theta0\": %.17g,\n", e,
                theta, div_u, theta0);
    std::printf("\"closures\": [\n");
    bool first_closure = true;
    for (auto g : {RadialDistributionModel::volfson, RadialDistributionModel::henderson,
                   RadialDistributionModel::torquato})
        for (auto chi : {DissipationModel::jenkins_richman, DissipationModel::printed}) {
            Closures c;
            c.g.model = g;
            c.chi.model = chi;
            using F = std::function<double(double)>;
            const std::vector<std::pair<std::string, F>> fs = {
                {"g", [&](double n) { return c.g.value(n, e); }},
                {"g_derivative", [&](double n) { return c.g.derivative(n, e); }},
                {"g_second_derivative", [&](double n) { return c.g.second_derivative(n, e); }},
                {"p", [&](double n) { return jenkins_richman(n, e, c).p; }},
                {"xi", [&](double n) { return jenkins_richman(n, e, c).xi; }},
                {"eta", [&](double n) { return jenkins_richman(n, e, c).eta; }},
                {"kappa", [&](double n) { return jenkins_richman(n, e, c).kappa; }},
                {"lambda_", [&](double n) { return jenkins_richman(n, e, c).lambda; }},
                {"p_derivative", [&](double n) { return jenkins_richman_derivative(n, e, c).p; }},
                {"eta_derivative",
                 [&](double n) { return jenkins_richman_derivative(n, e, c).eta; }},
                {"lambda_derivative",
                 [&](double n) { return jenkins_richman_derivative(n, e, c).lambda; }},
                {"dissipation_coefficient",
                 [&](double n) { return collisional_dissipation_coefficient(n, e, c); }},
                {"uniform_dissipation_coefficient",
                 [&](double n) { return uniform_dissipation_coefficient(n, e, c); }},
                {"dissipation",
                 [&](double n) { return collisional_dissipation(n, theta, div_u, e, c); }},
                {"uss_theta", [&](double n) { return uniform_shear_state(n, e, c).theta; }},
                {"uss_p_xy", [&](double n) { return uniform_shear_state(n, e, c).p_xy; }},
                {"haff_time", [&](double n) { return haff_time(n, e, theta0, c); }},
            };
            std::printf("%s{\"g_model\": \"%s\", \"chi_model\": \"%s\"", first_closure ? "" : ",\n",
                        to_string(g), to_string(chi));
            first_closure = false;
            for (const auto& [name, f] : fs) {
                std::printf(", \"%s\": [", name.c_str());
                for (std::size_t k = 0; k < nu.size(); ++k)
                    std::printf("%s%.17g", k ? ", " : "", f(nu[k]));
                std::printf("]");
            }
            std::printf("}");
        }
    std::printf("],\n\"yoon_jenkins\": [");
    bool first = true;
    for (double eb : {0.5, 0.85, 0.885, 1.0})
        for (double mu : {0.0, 0.1, 0.2, 0.5}) {
            std::printf("%s[%.17g, %.17g, %.17g]", first ? "" : ", ", eb, mu,
                        yoon_jenkins_restitution(eb, mu));
            first = false;
        }
    std::printf("]}\n");
    return 0;
}
