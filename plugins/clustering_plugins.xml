<library path="lib/libdepth_polygon_nav_plugins">
</library>
