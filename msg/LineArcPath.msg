# A planned path as straight segments and circular arcs, exactly as the planner produced it.
std_msgs/Header header
LineArcPiece[] pieces
# Sum of the piece lengths (m) and the smallest distance from the path to any obstacle (m).
float64 length
float64 clearance
