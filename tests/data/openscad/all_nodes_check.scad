// A model for comparing csgrt's --facets=openscad spans with openscad's STL of the same model.
$fn = 24;
difference() {
	cube([20, 20, 10], center = true);
	for (x = [-6, 0, 6]) for (y = [-6, 0, 6])
		translate([x, y, 0]) cylinder(r = 2, h = 12, center = true);
	translate([0, 0, 5]) sphere(r = 6);
}
translate([0, 0, -5]) rotate([0, 0, 10]) cylinder(r1 = 8, r2 = 3, h = 4, $fn = 7);
intersection() {
	translate([15, 0, 0]) sphere(r = 5, $fn = 30);
	translate([15, 0, 0]) cube(8, center = true);
}
