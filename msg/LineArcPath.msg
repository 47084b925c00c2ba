# A planned path as straight segments and circular arcs, exactly as the planner produced it.
std_msgs/Header header
# The goal it leads to (PlanStatusStamped.goal_id); empty for an answer of the ~plan service.
string goal_id
LineArcPiece[] pieces
# Sum of the piece lengths (m) and the smallest distance from the path to any obstacle (m).
float64 length
float64 clearance
