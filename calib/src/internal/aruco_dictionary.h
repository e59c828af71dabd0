#pragma once
// The OpenCV aruco dictionary for a board file's dictionary name (private to calib/).
#include <opencv2/aruco.hpp>
#include <string>

namespace facecap::calib::detail {

// Throws facecap::Error (malformed) for a name that is not an OpenCV predefined dictionary.
cv::Ptr<cv::aruco::Dictionary> aruco_dictionary(const std::string& name);
// How many codes a dictionary ("tag36h11" or an aruco name) holds; 0 for an unknown name.
int dictionary_size(const std::string& name);

}  // namespace facecap::calib::detail
