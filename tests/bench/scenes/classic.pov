// The classic CSG figure: (cube n sphere) - three cylinders (5 primitives).
// Written by tests/bench/gen_scenes.py; the same scene as classic.json.
// povray +Iclassic.pov +W1920 +H1080 +WT2 -A +Q9
#version 3.7;
global_settings { assumed_gamma 1.0 ambient_light rgb 1 }
background { color rgb <0.1, 0.1, 0.12> }
camera {
  perspective
  location <3.6, 2.8, 4.4>
  up <0, 1, 0>
  right <-1.77778, 0, 0>
  angle 54.0222
  look_at <0, 0, 0>
}
light_source { <5, 8, 6> color rgb <60, 60, 60> fade_distance 1 fade_power 2 }
#declare T_red = texture { pigment { color rgb <0.85, 0.12, 0.1> } finish { ambient 0.1 diffuse 1 specular 0 } }
#declare T_blue = texture { pigment { color rgb <0.15, 0.3, 0.85> } finish { ambient 0.1 diffuse 1 specular 0 } }
#declare T_green = texture { pigment { color rgb <0.15, 0.7, 0.2> } finish { ambient 0.1 diffuse 1 specular 0 } }
difference {
  intersection {
    box { <-1, -1, -1>, <1, 1, 1> texture { T_red } }
    sphere { <0, 0, 0>, 1.35 texture { T_blue } }
  }
  union {
    cylinder { <-2, 0, 0>, <2, 0, 0>, 0.55 }
    cylinder { <0, -2, 0>, <0, 2, 0>, 0.55 }
    cylinder { <0, 0, -2>, <0, 0, 2>, 0.55 }
    texture { T_green }
  }
}
