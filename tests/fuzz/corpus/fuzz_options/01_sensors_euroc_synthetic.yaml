# sensors: EuRoC ASL playback of the synthetic sequence that deploy/setup.sh writes.
# Point `dataset` at a real EuRoC folder (e.g. MH_01_easy/, the one holding mav0/) to play that.
backend: euroc
dataset: build/data/euroc_synthetic   # relative paths are from the repository root
reader:
  camera: cam0                        # folder under mav0/
player:
  rate: 1.0                           # 1 = recorded rate, 0 = as fast as possible
  loop: true
stamp: wall                           # wall: stamp at publication (as a live driver); recorded: dataset time
camera_frame_id: cam_front
imu_frame_id: imu
progress_period_s: 5.0
