// Weld-neck flange with raised face and bolt holes.
// Artisan sample model -- units: millimetres, Z axis = flange axis.
// The raised face sits on z = 0, the weld neck points to +Z.
// Overall size: 250 x 250 x 85 mm.

$fn = 48;                 // facets on full circles

// ---- parameters ----------------------------------------------------------
flange_od      = 250;     // outside diameter of the flange disc
flange_t       = 24;      // disc thickness (without raised face)
rf_d           = 175;     // raised-face diameter
rf_h           = 2;       // raised-face height
hub_base_d     = 170;     // hub diameter where it meets the disc
neck_od        = 141.3;   // pipe OD the neck is welded to (5" NPS)
bore_d         = 128.2;   // bore = pipe ID (5" schedule 40)
hub_len        = 44;      // length of the tapered hub
neck_len       = 15;      // straight part of the neck
bevel          = 4;       // weld bevel (radial) at the neck end
bolt_n         = 8;       // number of bolt holes
bolt_pcd       = 210;     // bolt-circle diameter
bolt_hole_d    = 22;      // bolt-hole diameter

// derived heights
z_disc_bot = rf_h;
z_disc_top = rf_h + flange_t;
z_hub_top  = z_disc_top + hub_len;
z_neck_top = z_hub_top + neck_len;

// Half cross-section (r, z) of the flange, revolved about Z.
module profile() {
    polygon([
        [bore_d / 2,           0],
        [rf_d / 2,             0],
        [rf_d / 2,             z_disc_bot],
        [flange_od / 2,        z_disc_bot],
        [flange_od / 2,        z_disc_top],
        [hub_base_d / 2,       z_disc_top],
        [neck_od / 2,          z_hub_top],
        [neck_od / 2,          z_neck_top - bevel],
        [neck_od / 2 - bevel,  z_neck_top],
        [bore_d / 2,           z_neck_top]
    ]);
}

module weld_neck_flange() {
    difference() {
        rotate_extrude() profile();
        // bolt holes through the disc (and the raised-face ring is not hit)
        for (i = [0 : bolt_n - 1])
            rotate([0, 0, 360 / bolt_n * (i + 0.5)])
                translate([bolt_pcd / 2, 0, -1])
                    cylinder(d = bolt_hole_d, h = z_disc_top + 2, $fn = 24);
    }
}

weld_neck_flange();
