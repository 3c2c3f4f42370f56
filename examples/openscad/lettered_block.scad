// Lettering as OpenSCAD users write it: a name engraved 1 deep in a block's front face and a
// bold label standing on its top, in the default font (Liberation Sans).
difference() {
  cube([60, 20, 20], center = true);
  translate([0, -9, 0]) rotate([90, 0, 0])
    linear_extrude(2) text("csgrt", size = 10, halign = "center", valign = "center");
}
translate([0, 0, 10]) linear_extrude(2)
  text("CSG", size = 8, font = "Liberation Sans:style=Bold", halign = "center", valign = "center");
