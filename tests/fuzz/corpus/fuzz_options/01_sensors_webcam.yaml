# sensors, live-camera backend: a webcam as the front camera (calibrate it and fill in the
# intrinsics; these are a typical 640x480 webcam's, about 60 degrees horizontal field of view).
backend: camera
camera:
  source: "0"              # device index, /dev/videoN, a video file, or an image sequence "dir/%04d.png"
  width_px: 640
  height_px: 480
  rate_hz: 15
  intrinsics: {width_px: 640, height_px: 480, fx_px: 550, fy_px: 550, cx_px: 319.5, cy_px: 239.5}
jpeg_quality: 80
camera_frame_id: cam_front
