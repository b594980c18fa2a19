// Flanged gate valve (OS&Y style): body, two flanged ends, bonnet, yoke,
// stem and handwheel.
// Artisan sample model -- units: millimetres.
// Pipe axis = X (flange faces at x = +-200), stem/handwheel axis = +Z.
// Overall size: 400 x 250 x 414 mm.

$fn = 40;

// ---- parameters ----------------------------------------------------------
face_to_face   = 400;     // distance between the two flange faces
flange_od      = 220;
flange_t       = 22;
flange_bolts   = 8;
flange_pcd     = 180;
flange_hole_d  = 18;
neck_od        = 150;     // pipe-like run between flanges and body
bore_d         = 100;     // through bore (nominal size 100)
body_len       = 170;     // length of the central body (along X)
body_h         = 210;     // height of the central body (along Z)
body_w         = 190;     // width of the central body (along Y)
bonnet_d       = 120;
bonnet_top     = 165;     // z of the bonnet flange top face
bonnet_fl_d    = 170;
bonnet_fl_t    = 18;
bonnet_bolts   = 8;
yoke_top       = 262;     // z of the yoke head
stem_d         = 28;
stem_top       = 304;
wheel_z        = 280;     // handwheel mid-plane
wheel_d        = 250;     // handwheel outside diameter
wheel_rim      = 20;      // rim (tube) diameter
wheel_spokes   = 4;

// ---- parts ---------------------------------------------------------------
module end_flange(sign) {
    // flange disc whose outer face is at x = sign * face_to_face/2
    x_out = sign * face_to_face / 2;
    translate([x_out - (sign > 0 ? flange_t : 0), 0, 0])
        rotate([0, 90, 0])
            difference() {
                cylinder(d = flange_od, h = flange_t);
                for (i = [0 : flange_bolts - 1])
                    rotate([0, 0, 360 / flange_bolts * (i + 0.5)])
                        translate([flange_pcd / 2, 0, -1])
                            cylinder(d = flange_hole_d, h = flange_t + 2, $fn = 20);
            }
}

module body() {
    // run pipe between the flanges
    rotate([0, 90, 0]) cylinder(d = neck_od, h = face_to_face - 2, center = true);
    // central "pot" of the valve: an ellipsoid
    scale([body_len / 2, body_w / 2, body_h / 2]) sphere(r = 1, $fn = 36);
    // bonnet
    cylinder(d = bonnet_d, h = bonnet_top - bonnet_fl_t);
    translate([0, 0, bonnet_top - 2 * bonnet_fl_t])
        cylinder(d = bonnet_fl_d, h = 2 * bonnet_fl_t);
    // bonnet bolt heads (hexagons)
    for (i = [0 : bonnet_bolts - 1])
        rotate([0, 0, 360 / bonnet_bolts * (i + 0.5)])
            translate([bonnet_fl_d / 2 - 14, 0, bonnet_top - 1])
                cylinder(d = 16, h = 11, $fn = 6);
}

module yoke() {
    // two arms from the bonnet flange to the yoke head
    for (s = [-1, 1])
        translate([-12, s * 52 - 9, bonnet_top - 1])
            cube([24, 18, yoke_top - bonnet_top + 1]);
    // yoke head (stem nut housing)
    translate([0, 0, yoke_top - 22]) cylinder(d = 56, h = 22);
    translate([-20, -61, yoke_top - 22]) cube([40, 122, 22]);
}

module stem() {
    translate([0, 0, bonnet_top - 1]) cylinder(d = stem_d, h = stem_top - bonnet_top + 1);
}

module handwheel() {
    translate([0, 0, wheel_z]) {
        // rim: a torus
        rotate_extrude($fn = 48)
            translate([wheel_d / 2 - wheel_rim / 2, 0]) circle(d = wheel_rim, $fn = 16);
        // hub
        translate([0, 0, -15]) cylinder(d = 60, h = 30);
        // spokes
        for (i = [0 : wheel_spokes - 1])
            rotate([0, 0, 360 / wheel_spokes * i + 45])
                rotate([0, 90, 0]) cylinder(d = 16, h = wheel_d / 2 - wheel_rim / 2, $fn = 12);
    }
}

difference() {
    union() {
        end_flange(-1);
        end_flange(+1);
        body();
        yoke();
        stem();
        handwheel();
    }
    // through bore along the pipe axis
    rotate([0, 90, 0]) cylinder(d = bore_d, h = face_to_face + 2, center = true);
}
