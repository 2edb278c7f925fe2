# A detector's objects for one scan (storm_node, storm run --out): topic .../detections.
std_msgs/Header header  # stamp: the scan's stamp; frame_id: the world frame
string detector         # storm | storm-ng | dynablox | lvdot-nc
Detection[] detections
