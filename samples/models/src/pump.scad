// End-suction centrifugal pump casing: spiral volute, axial suction nozzle,
// tangential discharge nozzle pointing up, casing feet, bearing bracket
// with its own foot, and the shaft end.
// Artisan sample model -- units: millimetres.
// Shaft axis = Y (suction flange on the -Y side, shaft end on +Y),
// discharge flange on top (+Z), feet standing on z = -300.
// Overall size: 559.65 x 590 x 600 mm.

$fn = 40;

// ---- parameters ----------------------------------------------------------
r_tongue     = 190;     // volute outer radius at the tongue (start)
r_throat     = 255;     // volute outer radius after 360 degrees
casing_w     = 130;     // width of the volute's straight part (along Y)
taper_w      = 35;      // width of each chamfered side band
taper_scale  = 0.88;    // side bands shrink to this scale
neck_top     = 101;     // the volute neck rises to this z
dis_od       = 130;     // discharge nozzle OD
dis_bore     = 100;
dis_top      = 300;     // top face of the discharge flange
dis_fl_od    = 230;
dis_fl_t     = 22;
suc_od       = 170;     // suction nozzle OD
suc_bore     = 130;
suc_face     = -210;    // y of the suction flange face
suc_fl_od    = 280;
suc_fl_t     = 24;
fl_holes     = 8;
fl_hole_d    = 20;
brg_d        = 160;     // bearing bracket housing diameter
brg_y0       = 170;
brg_y1       = 320;
shaft_d      = 48;
shaft_end    = 380;
floor_z      = -300;    // underside of all feet
foot_x       = 150;     // casing feet at x = +-foot_x

// ---- volute ----------------------------------------------------------------
// 2-D spiral in the (x, z) plane: radius grows linearly from r_tongue at
// angle 0 (+X axis) to r_throat after a full turn (counter-clockwise).
function spiral(steps = 48) =
    [for (i = [0 : steps]) let(a = 360 * i / steps,
                               r = r_tongue + (r_throat - r_tongue) * i / steps)
        [r * cos(a), r * sin(a)]];

module volute_2d() { polygon(spiral()); }
module neck_2d()   { translate([r_tongue, 0]) square([r_throat - r_tongue, neck_top]); }

// everything built with the extrusion axis along local Z is turned so that
// local Z becomes -Y (front, suction side) and local Y becomes +Z (up)
module to_pump() { rotate([90, 0, 0]) children(); }

module volute() {
    to_pump() {
        linear_extrude(height = casing_w, center = true)
            union() { volute_2d(); neck_2d(); }
        // chamfered side bands; they start 5 mm inside the straight part so
        // that no faces are coplanar
        for (m = [0, 1]) mirror([0, 0, m])
            translate([0, 0, casing_w / 2 - 5])
                linear_extrude(height = taper_w + 5, scale = taper_scale)
                    volute_2d();
    }
}

// ---- nozzles ---------------------------------------------------------------
module flange_disc(od, t, pcd) {
    difference() {
        cylinder(d = od, h = t);
        for (i = [0 : fl_holes - 1])
            rotate([0, 0, 360 / fl_holes * (i + 0.5)])
                translate([pcd / 2, 0, -1]) cylinder(d = fl_hole_d, h = t + 2, $fn = 16);
    }
}

dis_x = (r_tongue + r_throat) / 2;   // discharge axis

module discharge() {
    // transition from the rectangular neck to the round nozzle
    hull() {
        translate([r_tongue + 3, -casing_w / 2 + 5, neck_top - 6])
            cube([r_throat - r_tongue - 6, casing_w - 10, 1]);
        translate([dis_x, 0, 180]) cylinder(d = dis_od - 4, h = 1);
    }
    translate([dis_x, 0, 150]) cylinder(d = dis_od, h = dis_top - 150 - 4);
    translate([dis_x, 0, dis_top - dis_fl_t])
        rotate([0, 0, 180 / $fn]) flange_disc(dis_fl_od, dis_fl_t, dis_fl_od - 46);
}

module suction() {
    // nozzle along -Y, flange face at y = suc_face
    translate([0, suc_face, 0]) rotate([-90, 0, 0]) {
        translate([0, 0, 4]) cylinder(d = suc_od, h = -suc_face - 4 - casing_w / 2 + 10);
        rotate([0, 0, 180 / $fn]) flange_disc(suc_fl_od, suc_fl_t, suc_fl_od - 50);
    }
}

// ---- bearing bracket, shaft --------------------------------------------------
module bracket() {
    rotate([-90, 0, 0]) {
        // adapter cone from the casing back to the bearing housing; it ends
        // inside the housing so the two surfaces cross cleanly
        translate([0, 0, casing_w / 2 - 5])
            cylinder(d1 = 300, d2 = brg_d - 8, h = brg_y0 - casing_w / 2 + 25);
        rotate([0, 0, 180 / $fn])
            translate([0, 0, brg_y0]) cylinder(d = brg_d, h = brg_y1 - brg_y0);
        translate([0, 0, brg_y1 - 5]) cylinder(d = shaft_d, h = shaft_end - brg_y1 + 5, $fn = 24);
    }
}

// ---- feet --------------------------------------------------------------------
module foot_pad(cx, cy, sx, sy, t = 22) {
    difference() {
        translate([cx - sx / 2, cy - sy / 2, floor_z]) cube([sx, sy, t]);
        for (dy = [-1, 1])
            translate([cx, cy + dy * (sy / 2 - 22), floor_z - 1])
                cylinder(d = 18, h = t + 2, $fn = 16);
    }
}

module feet() {
    for (s = [-1, 1]) {
        // leg from the pad up into the volute
        translate([s * foot_x - 25, -45, floor_z + 10]) cube([50, 90, 150 - 10 + 20 + 0.5]);
        foot_pad(s * foot_x, 0, 110, 170);
    }
    // bearing-bracket foot: web up into the housing + pad
    translate([-60, 240, floor_z + 10]) cube([120, 40, -floor_z - 10 - brg_d / 2 + 20]);
    foot_pad(0, 260, 200, 90);
}

difference() {
    union() {
        volute();
        discharge();
        suction();
        bracket();
        feet();
    }
    // nozzle bores (blind, they end inside the casing)
    translate([dis_x, 0, 170]) rotate([0, 0, 90 / $fn]) cylinder(d = dis_bore, h = dis_top);
    translate([0, suc_face - 1, 0]) rotate([-90, 0, 0])
        rotate([0, 0, 90 / $fn]) cylinder(d = suc_bore, h = -suc_face - 20);
}
