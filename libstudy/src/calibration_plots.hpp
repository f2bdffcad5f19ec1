#pragma once
// The calibration's pictures: each response's surface over the two main factors as a contour
// map with the measured level drawn, the design points and the optimum; and the surfaces'
// predictions against the simulated piles (design runs and confirmations).
#include "clumpkit/study/calibration.hpp"

#include <string>

namespace clumpkit::study {

// Contours of `response` over factors 0 and 1 (coded -1..1), the others held at the optimum.
// Needs at least two factors.
std::string contour_svg(const CalibrationResult& r, const Response& response);
// Every run's simulated response against the surface's prediction there, a panel per response,
// the line y = x, and the confirmation mean with its 95 % CI at the optimum's prediction.
std::string predicted_vs_simulated_svg(const CalibrationResult& r);

}  // namespace clumpkit::study
