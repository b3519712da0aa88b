"""Shared fixtures of the Python tests."""

import numpy as np
import pytest

import dhm


@pytest.fixture(scope="session")
def human_model() -> "dhm.Model":
    return dhm.Model.human()


@pytest.fixture()
def rng() -> np.random.Generator:
    return np.random.default_rng(34)
