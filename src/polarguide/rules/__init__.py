"""Regulatory checks: IMO SGISC parametric roll Level 1 and 2 (:mod:`polarguide.rules.sgisc`),
ABS susceptibility (:mod:`polarguide.rules.abs_guide`), all of them on one loading
(:mod:`polarguide.rules.check`), and the IMO MSC.1/Circ.1228 screening
(:mod:`polarguide.rules.circ1228`).

What is computed (methods-reference sections 3.2, 4.2-4.4, 7 and 8; the provenance of every
formula and constant is stated there and repeated at each constant below):

* **SGISC Level 1** (MSC.1/Circ.1627): the amplitude of the GM variation in the standard wave
  (length L, height L S_W) from the transverse waterplane inertia at the high and low drafts
  ``d_H``, ``d_L`` (same trim), ``dGM1 = (I_H - I_L) / (2 V)``; where the hull is not wall-sided
  enough for that formula (``(V_D - V) / (A_W (D - d)) < 1``) the GM is computed in the wave
  itself, balanced in sinkage and trim at crest positions 0.1 L apart, and
  ``dGM1 = (GM_max - GM_min) / 2``. Not vulnerable if ``dGM1 / GM <= R_PR``.
* **SGISC Level 2, C1**: the 16 regular-wave cases (weights W_i, lengths lambda_i, heights H_i)
  with mean GM and GM amplitude on each wave and the speed of principal parametric resonance.
* **SGISC Level 2, C2**: the 306 sea states of IACS Rec.34; in each, Grim's effective wave of
  length L (Bretschneider spectrum in Hs, Tz) sets a regular-wave height; the 1.5-DOF roll model
  (dynamic roll on quasi-static KN tables balanced in sinkage and trim) is run at K V_S
  (K = 1, 0.866, 0.5) in head and following seas and at zero speed; C_j = 1 when the roll
  exceeds 25 deg; C2 is the average of the seven weighted sums.
* **ABS susceptibility** (ABS Guide 2004, as recalled): the damped Mathieu test at wave length
  Lpp over the speed range 0..V_S in head and following seas, with GM_m and GM_a from the GM in
  waves at a design wave height.

Several regulatory constants are known only from memory or from a third-party implementation.
Their values, sources and status live in :data:`polarguide.constants.REGISTRY` (one definition
each); the report and its JSON name every constant used that is not verified against its text.

Project choices and limits (not regulation text):

* d_full, the full-load draft of Level 1's low draft, is the deepest loading in the ship file
  (``d_full_m`` overrides it); the depth D is the moulded depth, not modified for hatch coamings.
* The C1 logic ``C_i = 0 if (GM_w > 0 and dGM/GM_w < R_PR) or V_PR > V_S`` is the physically
  consistent reading of the recalled text; the exact and/or wording is unverified. Level 2 is
  passed when C1 <= R_PR1 or C2 <= R_PR2.
* The natural roll period uses the ship file's kxx plus the added inertia of the loading's
  cached BEM coefficients at the natural roll frequency (:mod:`polarguide.hydro.bem`; without
  a valid cache, :func:`polarguide.hydro.damping.added_roll_inertia`: an assumed 20 % of the dry
  inertia), and the damping is the ship file's ``[damping]`` or the simplified Ikeda method at
  each speed (``b1 + b2 p|p|`` fitted over 2-40 deg) with its wave part from the same BEM
  coefficients; as the roll models (:func:`polarguide.roll.simulate.roll_parameters`); see
  :func:`roll_properties`.
* Hydrostatics in waves are Froude-Krylov (no Smith effect), balanced quasi-statically in sinkage
  and trim; in C2 each sea state is represented by one regular wave (the effective wave height,
  crest moving along the hull at the encounter rate), run to a steady state from 5 deg.

Units: SI inside (m, s, rad, kg); knots and degrees only in the report and the command line.
"""
