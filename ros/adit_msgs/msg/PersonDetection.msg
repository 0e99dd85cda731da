# One person seen by adit's onboard person detector, in the camera's optical frame
# (z forward, x right, y down) named by the PersonDetections header.
float32 azimuth      # rad, left of the optical axis is positive
float32 elevation    # rad, above the optical axis is positive
float32 range        # m, to the person's centre
float32 height       # m, the person's apparent height
float32 confidence   # 0..1
geometry_msgs/Point position  # m, the same point in the optical frame
