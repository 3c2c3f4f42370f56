// A mounting bracket: a few dozen booleans on $fn = 64 curves (the README's timing model).
$fn = 64;

module plate() {
	difference() {
		hull_free_rounded_plate();
		// a grid of bolt holes with counterbores
		for (x = [-30 : 15 : 30]) for (y = [-15 : 15 : 15]) {
			translate([x, y, -5]) cylinder(d = 5, h = 10);
			translate([x, y, 1.5]) cylinder(d = 9, h = 3);
		}
	}
}

// Rounded corners from cylinders and boxes (no hull: csgrt reads the plain booleans).
module hull_free_rounded_plate() {
	union() {
		cube([80, 40, 8], center = true);
		for (x = [-40, 40]) translate([x, 0, 0]) cylinder(r = 20, h = 8, center = true);
	}
}

module rib(x) {
	translate([x, 0, 4]) difference() {
		rotate([90, 0, 0]) cylinder(r = 14, h = 4, center = true);
		translate([0, 0, -15]) cube([40, 10, 30], center = true);
		rotate([90, 0, 0]) cylinder(r = 6, h = 10, center = true);
	}
}

color([0.55, 0.6, 0.65]) plate();
color([0.8, 0.45, 0.2]) {
	rib(-22.5);
	rib(22.5);
}
color([0.3, 0.5, 0.8]) translate([0, 0, 4]) difference() {
	sphere(r = 10);
	translate([0, 0, -10]) cube(20, center = true);
	cylinder(r = 4, h = 30, center = true);
}
