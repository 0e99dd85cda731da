# What the person detector found in one camera image: header.stamp is the image's capture
# time, header.frame_id its optical frame (camera_color_optical_frame). Empty when it saw no one.
std_msgs/Header header
PersonDetection[] detections
