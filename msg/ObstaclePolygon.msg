# One obstacle in the plane of the enclosing message's frame (metres).
# Vertices are counter-clockwise; the closing edge from the last vertex to the first is implied; z is unused.
uint32 id
geometry_msgs/Polygon polygon
