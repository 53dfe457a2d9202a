# SYNTHETIC housing FRF set for the mt_3rd_overdrive model (config/models/mt_3rd_overdrive.yaml).
# NOT MEASURED and not from a FEM model: hand-made numbers for the vertical slice of the housing
# estimator. Format and equations: transmission_sim/model/housing.py (module docstring).
#
# Inertance of each path: A(f) = sum_r -w^2 A_r / (w_r^2 - w^2 + 2 i zeta_r w_r w), w = 2 pi f,
# A_r = modal_constant_m_s2_n ((m/s^2)/N). Inputs are gear-mesh forces along the line of action (N),
# outputs the acceleration of housing point p1 in x, y, z (m/s^2).
#
# How the numbers were made: five shared housing modes (1380 Hz 3 %, 2150 Hz 2.5 %, 3050 Hz 4 %,
# 4200 Hz 3 %, 5400 Hz 5 %); modal constant of mode r = phi_r(output) * psi_r(input) with invented
# participations (|phi| <= 0.1, |psi| <= 0.9), rounded to 1e-4, terms below 0.004 left out. A
# 100 N mesh-force fluctuation gives about 1-100 m/s^2 (peaks |A| up to ~1.5 (m/s^2)/N at 1380 Hz,
# about 0.01-0.2 (m/s^2)/N above the modes).
name: synthetic_mt_housing
description: >-
  SYNTHETIC, NOT MEASURED: invented modal inertances (five housing modes between 1.3 and 5.5 kHz,
  damping 2.5-5 %) from the three gear-mesh forces of mt_3rd_overdrive to a housing point p1 in
  x, y, z. For developing and testing the estimator only; its accelerations are of a plausible
  order (1-100 m/s^2 per 100 N of mesh-force fluctuation) but belong to no real gearbox.
source: "hand-made for transmission_sim; structure after seed 000 eq. 4-6 (MISO inertance FRFs)"
inputs: [headset, gear_3rd, gear_unloaded]
outputs: [p1_x, p1_y, p1_z]
paths:
  - input: headset
    output: p1_x
    modes:
      - {natural_frequency_hz: 1380.0, damping_ratio: 0.030, modal_constant_m_s2_n: 0.0900}
      - {natural_frequency_hz: 2150.0, damping_ratio: 0.025, modal_constant_m_s2_n: 0.0100}
      - {natural_frequency_hz: 3050.0, damping_ratio: 0.040, modal_constant_m_s2_n: 0.0420}
      - {natural_frequency_hz: 4200.0, damping_ratio: 0.030, modal_constant_m_s2_n: 0.0200}
  - input: gear_3rd
    output: p1_x
    modes:
      - {natural_frequency_hz: 1380.0, damping_ratio: 0.030, modal_constant_m_s2_n: 0.0600}
      - {natural_frequency_hz: 2150.0, damping_ratio: 0.025, modal_constant_m_s2_n: -0.0160}
      - {natural_frequency_hz: 3050.0, damping_ratio: 0.040, modal_constant_m_s2_n: -0.0300}
      - {natural_frequency_hz: 4200.0, damping_ratio: 0.030, modal_constant_m_s2_n: 0.0450}
  - input: gear_unloaded
    output: p1_x
    modes:
      - {natural_frequency_hz: 1380.0, damping_ratio: 0.030, modal_constant_m_s2_n: 0.0300}
      - {natural_frequency_hz: 2150.0, damping_ratio: 0.025, modal_constant_m_s2_n: 0.0120}
      - {natural_frequency_hz: 3050.0, damping_ratio: 0.040, modal_constant_m_s2_n: -0.0540}
      - {natural_frequency_hz: 4200.0, damping_ratio: 0.030, modal_constant_m_s2_n: -0.0250}
  - input: headset
    output: p1_y
    modes:
      - {natural_frequency_hz: 1380.0, damping_ratio: 0.030, modal_constant_m_s2_n: 0.0270}
      - {natural_frequency_hz: 2150.0, damping_ratio: 0.025, modal_constant_m_s2_n: 0.0450}
      - {natural_frequency_hz: 3050.0, damping_ratio: 0.040, modal_constant_m_s2_n: -0.0280}
      - {natural_frequency_hz: 4200.0, damping_ratio: 0.030, modal_constant_m_s2_n: -0.0080}
      - {natural_frequency_hz: 5400.0, damping_ratio: 0.050, modal_constant_m_s2_n: 0.0420}
  - input: gear_3rd
    output: p1_y
    modes:
      - {natural_frequency_hz: 1380.0, damping_ratio: 0.030, modal_constant_m_s2_n: 0.0180}
      - {natural_frequency_hz: 2150.0, damping_ratio: 0.025, modal_constant_m_s2_n: -0.0720}
      - {natural_frequency_hz: 3050.0, damping_ratio: 0.040, modal_constant_m_s2_n: 0.0200}
      - {natural_frequency_hz: 4200.0, damping_ratio: 0.030, modal_constant_m_s2_n: -0.0180}
      - {natural_frequency_hz: 5400.0, damping_ratio: 0.050, modal_constant_m_s2_n: -0.0280}
  - input: gear_unloaded
    output: p1_y
    modes:
      - {natural_frequency_hz: 1380.0, damping_ratio: 0.030, modal_constant_m_s2_n: 0.0090}
      - {natural_frequency_hz: 2150.0, damping_ratio: 0.025, modal_constant_m_s2_n: 0.0540}
      - {natural_frequency_hz: 3050.0, damping_ratio: 0.040, modal_constant_m_s2_n: 0.0360}
      - {natural_frequency_hz: 4200.0, damping_ratio: 0.030, modal_constant_m_s2_n: 0.0100}
      - {natural_frequency_hz: 5400.0, damping_ratio: 0.050, modal_constant_m_s2_n: 0.0560}
  - input: headset
    output: p1_z
    modes:
      - {natural_frequency_hz: 1380.0, damping_ratio: 0.030, modal_constant_m_s2_n: -0.0450}
      - {natural_frequency_hz: 2150.0, damping_ratio: 0.025, modal_constant_m_s2_n: 0.0200}
      - {natural_frequency_hz: 3050.0, damping_ratio: 0.040, modal_constant_m_s2_n: -0.0560}
      - {natural_frequency_hz: 4200.0, damping_ratio: 0.030, modal_constant_m_s2_n: 0.0240}
      - {natural_frequency_hz: 5400.0, damping_ratio: 0.050, modal_constant_m_s2_n: 0.0300}
  - input: gear_3rd
    output: p1_z
    modes:
      - {natural_frequency_hz: 1380.0, damping_ratio: 0.030, modal_constant_m_s2_n: -0.0300}
      - {natural_frequency_hz: 2150.0, damping_ratio: 0.025, modal_constant_m_s2_n: -0.0320}
      - {natural_frequency_hz: 3050.0, damping_ratio: 0.040, modal_constant_m_s2_n: 0.0400}
      - {natural_frequency_hz: 4200.0, damping_ratio: 0.030, modal_constant_m_s2_n: 0.0540}
      - {natural_frequency_hz: 5400.0, damping_ratio: 0.050, modal_constant_m_s2_n: -0.0200}
  - input: gear_unloaded
    output: p1_z
    modes:
      - {natural_frequency_hz: 1380.0, damping_ratio: 0.030, modal_constant_m_s2_n: -0.0150}
      - {natural_frequency_hz: 2150.0, damping_ratio: 0.025, modal_constant_m_s2_n: 0.0240}
      - {natural_frequency_hz: 3050.0, damping_ratio: 0.040, modal_constant_m_s2_n: 0.0720}
      - {natural_frequency_hz: 4200.0, damping_ratio: 0.030, modal_constant_m_s2_n: -0.0300}
      - {natural_frequency_hz: 5400.0, damping_ratio: 0.050, modal_constant_m_s2_n: 0.0400}
