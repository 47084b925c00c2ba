# One piece of a line/arc path (thesis eq. 4.6/4.7), in the enclosing message's frame (metres; z unused).
uint8 LINE=0
uint8 ARC=1
uint8 type
geometry_msgs/Point from
geometry_msgs/Point to
# Arcs only: the circle, and the direction from `from` to `to` (true: counter-clockwise seen from +z).
geometry_msgs/Point center
float64 radius
bool ccw
