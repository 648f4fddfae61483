%YAML:1.0
# SPDX-License-Identifier: MIT
# A nominal pinhole calibration for the vivid test driver's 640x480 picture (the camera VM's
# dock_onboard case): f = 500 px, principal point at the centre, no distortion, camera looking
# down (optical axis along body +z, FRD). Not a measured calibration: vivid shows test patterns.
---
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 500., 0., 319.5, 0., 500., 239.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
avg_reprojection_error: 0.
R_F_C: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 0., -1., 0., 1., 0., 0., 0., 0., 1. ]
t_F_C: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ 0., 0., 0.05 ]
