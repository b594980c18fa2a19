// Axial duct fan: hub with nose cone, five twisted and pitched blades, a
// cylindrical shroud (duct) with mounting flanges at both ends, and a
// motor behind the hub held by four struts.
// Artisan sample model -- units: millimetres.
// Fan axis = Z (air flows towards +Z), shroud centred on the axis.
// Overall size: 880 x 880 x 264.83 mm.

$fn = 48;

// ---- parameters ----------------------------------------------------------
shroud_id     = 800;
shroud_wall   = 12;
shroud_z0     = -150;     // back end of the duct
shroud_z1     = 90;       // front end of the duct
flange_od     = 880;
flange_t      = 10;
flange_holes  = 12;
flange_hole_d = 14;
hub_d         = 220;
hub_z0        = -60;
hub_z1        = 60;
nose_len      = 55;       // nose cone (half ellipsoid) in front of the hub
motor_d       = 170;
motor_z0      = -135;
strut_n       = 4;
strut_w       = 24;       // strut width (tangential)
strut_t       = 14;       // strut thickness (axial)
strut_z       = -118;     // strut mid-plane
blade_n       = 5;
blade_root_r  = 95;       // blade starts inside the hub ...
blade_tip_r   = 406;      // ... and ends inside the shroud wall
root_chord    = 120;
root_thick    = 9;
tip_scale     = 1.5;      // chord/thickness at the tip relative to the root
root_pitch    = 50;       // blade angle against the rotation plane, degrees
tip_pitch     = 22;

// ---- parts ---------------------------------------------------------------
module shroud() {
    difference() {
        union() {
            translate([0, 0, shroud_z0])
                cylinder(d = shroud_id + 2 * shroud_wall, h = shroud_z1 - shroud_z0);
            // flanges at both ends
            for (z = [shroud_z0, shroud_z1 - flange_t])
                translate([0, 0, z]) cylinder(d = flange_od, h = flange_t);
        }
        // the duct's inner surface is rotated half a facet so that it does
        // not line up with the outer one (cleaner CSG)
        translate([0, 0, shroud_z0 - 1])
            rotate([0, 0, 180 / $fn])
                cylinder(d = shroud_id, h = shroud_z1 - shroud_z0 + 2);
        // bolt holes in both flanges
        for (i = [0 : flange_holes - 1])
            rotate([0, 0, 360 / flange_holes * (i + 0.5)])
                translate([(flange_od + shroud_id) / 4 + shroud_wall / 2, 0, shroud_z0 - 1])
                    cylinder(d = flange_hole_d, h = shroud_z1 - shroud_z0 + 2, $fn = 16);
    }
}

module hub() {
    translate([0, 0, hub_z0]) cylinder(d = hub_d, h = hub_z1 - hub_z0);
    translate([0, 0, hub_z1 - 1])
        scale([hub_d / 2, hub_d / 2, nose_len + 1]) sphere(r = 1, $fn = 40);
    // motor and its struts behind the hub
    translate([0, 0, motor_z0]) cylinder(d = motor_d, h = hub_z0 - motor_z0 + 1, $fn = 40);
    for (i = [0 : strut_n - 1])
        rotate([0, 0, 360 / strut_n * i + 45])
            translate([motor_d / 2 - 10, -strut_w / 2, strut_z - strut_t / 2])
                cube([shroud_id / 2 + shroud_wall / 2 - motor_d / 2 + 10, strut_w, strut_t]);
}

// 2-D blade section: thin lens-shaped aerofoil, chord along Y
module section() {
    scale([root_thick / 2, root_chord / 2]) circle(r = 1, $fn = 24);
}

// one blade along +X: twisted (pitch root_pitch -> tip_pitch) and tapered
module blade() {
    len = blade_tip_r - blade_root_r;
    // linear_extrude builds along +Z; rotate([0, 90, 0]) turns +Z into +X,
    // local X becomes -Z (axial) and local Y stays Y (tangential)
    translate([blade_root_r, 0, 0])
        rotate([0, 90, 0])
            linear_extrude(height = len, twist = root_pitch - tip_pitch,
                           scale = tip_scale, slices = 12)
                rotate([0, 0, root_pitch]) section();
}

union() {
    shroud();
    hub();
    for (i = [0 : blade_n - 1])
        rotate([0, 0, 360 / blade_n * i]) blade();
}
