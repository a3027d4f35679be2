#pragma once
// The operator page (docs/operator-page.md): one HTML document with its style and script inline, no
// external asset (it must work on a robot's network without the internet). It shows the live
// operator view (an MJPEG stream of the Fig. 5 canvas: the camera with features and ellipses,
// and the map from above with the trajectory and the robot), the health, the robot, the recent
// commands, frame time and latency (a server-sent event stream of the status), and the emergency
// stop (a button, and the Space or Escape key) with its resume (a button only: stopping must be
// quick, resuming deliberate).

#include <nlohmann/json.hpp>
#include <string>

namespace mimic::tools::teleop {

// The page with the status at the time of the request filled in (so it reads right before its
// script has run). `status` may be null (no frame yet, or the request was not authorized for
// it). `status_period_s`: how often the status arrives, from which the page judges it stale.
std::string OperatorPage(const nlohmann::json& status, bool operator_stop, double status_period_s);

// `text` with &, <, >, " and ' escaped for HTML.
std::string HtmlEscape(const std::string& text);

}  // namespace mimic::tools::teleop
