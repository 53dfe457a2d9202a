# Seed 001 DTE studies (001 Figures 12-15): the D2 -> D3 upshift of at8_d2_to_d3.yaml with the two
# spur pairs G5/G8 and G6/G10 completed as 001 treats them:
# - time-varying mesh stiffness from the contact ratio (single / double pair contact, eps 1.6;
#   elements/mesh_profile.py), in place of the mean stiffness only;
# - the driven wheels' centres on compliant supports along the line of action (bearing and shaft
#   stiffness in series with the mesh; elements/mesh_support.py): G8 at 6.7e7 N/m (chosen so that
#   the static transmission error of G5/G8 is 7x its rigid value, 1 + k_m/k_s = 1 + 4e8/6.7e7, the
#   7 -> 1 um of 001 Figure 15), G10 stiff (1e10 N/m);
# - no tip relief: config/studies/seed001_tip_relief.yaml adds it on G6/G10 (001 Figure 14), and
#   config/studies/seed001_support_stiffness.yaml stiffens the G8 support (001 Figure 15).
# 001 prints no gear data: every value here is a choice, listed in docs/seed_001_fit.md.
base: at8_d2_to_d3.yaml
name: at8_d2_to_d3_dte
description: >-
  Seed 001 8AT D2 -> D3 upshift with the spur pairs G5/G8, G6/G10 on a contact-ratio stiffness
  (eps 1.6) and the driven wheels on compliant supports (G8 6.7e7 N/m, G10 1e10 N/m): the
  dynamic transmission error per pair of 001 Figures 12-15.
overrides:
  model.bodies+:
    - {name: g8_support, mass_kg: 3.0}     # wheel G8 + P2 sun + P3 ring, with their share of the shaft
    - {name: g10_support, mass_kg: 4.0}    # wheel G10 + P2 ring + P3 carrier
  model.couplings.G5_G8.support_body: g8_support
  model.couplings.G5_G8.profile: {contact_ratio: 1.6, terms: 12}
  model.couplings.G6_G10.support_body: g10_support
  model.couplings.G6_G10.profile: {contact_ratio: 1.6, terms: 12}
  model.couplings+:
    - {type: mesh_support, name: G5_G8_support, mesh: G5_G8, body: g8_support, stiffness_n_m: 6.7e+07,
       damping_ratio: 0.05}
    - {type: mesh_support, name: G6_G10_support, mesh: G6_G10, body: g10_support, stiffness_n_m: 1.0e+10,
       damping_ratio: 0.05}
