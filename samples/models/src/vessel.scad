// Small vertical pressure vessel (receiver) on four legs: cylindrical shell
// with 2:1 ellipsoidal heads, top and side process nozzles, an inspection
// hatch, a bottom drain and lifting lugs.
// Artisan sample model -- units: millimetres.
// Vessel axis = Z, base plates standing on z = 0.
// Overall size: 561.93 x 496.93 x 860 mm.

$fn = 40;

// ---- parameters ----------------------------------------------------------
shell_d     = 400;
shell_z0    = 300;      // lower tangent line
shell_z1    = 680;      // upper tangent line
head_depth  = shell_d / 4;   // 2:1 ellipsoidal head
head_steps  = 10;
leg_n       = 4;
leg_w       = 60;       // square tube legs
leg_top     = 450;
base_plate  = 120;
base_t      = 12;
top_noz_od  = 60.3;     // N1 on the top head
top_noz_top = 860;
side_noz_od = 88.9;     // N2 on the shell, pointing +X
side_noz_z  = 600;
side_noz_x  = 330;      // flange face
hatch_od    = 150;      // inspection hatch on the -Y side
hatch_z     = 470;
hatch_y     = -265;     // outer face of the cover
drain_od    = 48.3;     // bottom drain
drain_z     = 110;      // flange face

// ---- vessel body: one revolved profile (shell + both heads) ---------------
function head(z_tl, sgn) =
    [for (i = [0 : head_steps]) let(a = 90 * i / head_steps)
        [shell_d / 2 * cos(a), z_tl + sgn * head_depth * sin(a)]];

module body() {
    bottom = head(shell_z0, -1);            // from the tangent line to the pole
    top    = head(shell_z1, +1);
    rotate_extrude()
        polygon(concat(
            [for (i = [head_steps : -1 : 0]) bottom[i]],   // pole -> tangent
            [for (i = [0 : head_steps]) top[i]]));          // tangent -> pole
}

// flange (disc with 4 or 8 bolt holes) on local +Z, face at z = 0
module flange(od, t, holes) {
    pcd = od - 0.32 * od;
    difference() {
        cylinder(d = od, h = t);
        for (i = [0 : holes - 1])
            rotate([0, 0, 360 / holes * (i + 0.5)])
                translate([pcd / 2, 0, -1]) cylinder(d = od / 9, h = t + 2, $fn = 12);
    }
}

// nozzle along local +Z: pipe from z = -len to 0 plus flange ending at z = 0
module nozzle(od, len, fl_od, fl_t, holes) {
    translate([0, 0, -len]) cylinder(d = od, h = len - 2, $fn = 24);
    translate([0, 0, -fl_t]) rotate([0, 0, 7.5]) flange(fl_od, fl_t, holes);
}

module legs() {
    for (i = [0 : leg_n - 1])
        rotate([0, 0, 360 / leg_n * i + 45]) {
            translate([shell_d / 2 + 8 - leg_w / 2, -leg_w / 2, base_t - 1])
                cube([leg_w, leg_w, leg_top - base_t + 1]);
            translate([shell_d / 2 + 8 - base_plate / 2, -base_plate / 2, 0])
                cube([base_plate, base_plate, base_t]);
        }
}

module lugs() {
    for (s = [-1, 1])
        translate([s * 120 - 8, -30, shell_z1 + 40])
            difference() {
                cube([16, 60, 60]);
                translate([-1, 30, 38]) rotate([0, 90, 0]) cylinder(d = 22, h = 18, $fn = 16);
            }
}

union() {
    body();
    legs();
    lugs();
    // N1: top nozzle
    translate([0, 0, top_noz_top]) rotate([0, 0, 4.5])
        nozzle(top_noz_od, top_noz_top - shell_z1 - 60, 150, 18, 4);
    // N2: side nozzle on +X
    translate([side_noz_x, 0, side_noz_z]) rotate([0, 90, 0])
        nozzle(side_noz_od, side_noz_x - shell_d / 2 + 30, 190, 20, 8);
    // inspection hatch on -Y: short neck + blind cover
    translate([0, hatch_y, hatch_z]) rotate([90, 0, 0]) {
        translate([0, 0, -(-hatch_y - shell_d / 2 + 40)])
            cylinder(d = hatch_od, h = -hatch_y - shell_d / 2 + 40 - 20);
        translate([0, 0, -24]) rotate([0, 0, 4.5]) cylinder(d = hatch_od + 70, h = 24);
    }
    // drain at the bottom pole
    translate([0, 0, drain_z]) rotate([180, 0, 0]) rotate([0, 0, 4.5])
        nozzle(drain_od, shell_z0 - head_depth - drain_z + 20, 110, 14, 4);
}
