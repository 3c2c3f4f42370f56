// A twisted, tapered column on a turned foot: a star swept up 30 units while it turns by 120
// degrees and shrinks to 60%, with a hole, and a profile revolved about z.
module star(n = 5, r1 = 10, r2 = 6)
  polygon([for (i = [0 : 2 * n - 1]) (i % 2 ? r2 : r1) * [cos(180 * i / n), sin(180 * i / n)]]);

linear_extrude(height = 30, twist = 120, scale = 0.6) difference() {
  star();
  circle(r = 3);
}
translate([0, 0, -4]) rotate_extrude($fn = 96) polygon([[3, 0], [12, 0], [12, 1], [8, 4], [3, 4]]);
