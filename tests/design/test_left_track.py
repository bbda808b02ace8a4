"""The left jaw between the motion's samples (design/motion.py ``left_track``).

The left jaw holds A′ on e_i at z_A′ at every angle of the motion, so its position between
two samples is the contact's track, not a straight line between them.  Interpolated, the
refined angles put the pushing module's own contact a hair inside the part, and the module
(whose lowest corner is A′) lost the heights just above z_A′: on the bundled isosceles
triangle every θ_d failed with "the pushing module cannot be flush on e_2".
"""

from __future__ import annotations

import numpy as np
import pytest

from jawopt import load_instance
from jawopt.design import design_jaws
from jawopt.design.motion import jaw_motion, left_track
from jawopt.design.segments import vertex_tracks
from jawopt.mechanics.contacts import edge_at

from ..conftest import ROOT


@pytest.fixture(scope="module")
def isosceles():
    return load_instance(ROOT / "instances" / "triangle-isosceles.json").replace(rotation_deg=60.0)


def test_the_left_jaw_between_samples_is_the_contact_track(isosceles):
    part = isosceles.canonical
    motion = jaw_motion(part, 2, 1, 3.0, 40.0, np.radians(52.0), isosceles.theta_d)
    assert motion.left_contact == (2, 3.0)
    fine, jaw, _ = vertex_tracks(part, motion, -1)
    assert np.allclose(jaw[::16], motion.x_left, atol=1e-12)  # the samples themselves
    exact = [edge_at(part, 2, float(th)).point_at_height(3.0)[0] for th in fine[1::7]]
    assert np.allclose(jaw[1::7], exact, atol=1e-12 * part.scale)
    assert np.allclose(left_track(part, motion, fine), jaw)
    # a straight line between samples misses it by more than the old tolerance
    linear = np.interp(fine, motion.thetas, motion.x_left)
    assert np.abs(linear - jaw).max() > 1e-9 * part.scale


def test_the_isosceles_triangle_gets_a_design(isosceles):
    result = design_jaws(isosceles, top=1)
    assert result.found, result.diagnosis()
    d = result.designs[0]
    assert d.pair == (2, 1)
    # the pushing module starts at A′ exactly
    push = next(m for m in d.left if m.edge == 2)
    assert push.z_lo == pytest.approx(d.z_ap, abs=1e-9 * result.report.part.scale)


def test_the_right_jaw_is_exact_while_it_holds_the_toppling_tip(isosceles):
    """Up to θ_hi of ``right_contact`` (the drive) the right jaw's refined positions are the
    tip's track on e_j; after it (the dwell) they are interpolated between samples."""
    from jawopt.design.motion import right_track

    part = isosceles.canonical
    motion = jaw_motion(part, 2, 1, 3.0, 40.0, np.radians(52.0), isosceles.theta_d)
    j, z_a, handover, hi = motion.right_contact
    assert (j, z_a, handover) == (1, 40.0, False) and hi >= np.radians(52.0) - 1e-12
    fine, jaw, _ = vertex_tracks(part, motion, +1)
    held = fine <= hi
    exact = [edge_at(part, 1, float(th)).point_at_height(40.0)[0] for th in fine[held][1::9]]
    assert np.allclose(jaw[held][1::9], exact, atol=1e-12 * part.scale)
    after = ~held
    assert after.any()
    assert np.allclose(jaw[after], np.interp(fine[after], motion.thetas, motion.x_right))
    assert np.allclose(right_track(part, motion, fine), jaw)
