import pytest

from sb3_sail.keywords import check_keywords
from sb3_sail.rewards.discriminator import Discriminator


def test_a_key_the_class_does_not_take_is_refused_naming_those_it_takes():
    check_keywords("disc_kwargs", {"learning_rate": 1e-4, "ent_coef": 0.0}, Discriminator)
    with pytest.raises(ValueError, match=r"disc_kwargs: Discriminator takes no argument 'lr'; it takes .*learning_rate"):
        check_keywords("disc_kwargs", {"lr": 1e-4}, Discriminator)
    # the arguments the caller fills in are not the user's to give
    with pytest.raises(ValueError, match="takes no argument 'obs_dim'"):
        check_keywords("disc_kwargs", {"obs_dim": 3}, Discriminator)


def test_yamls_key_without_a_space_is_explained():
    with pytest.raises(ValueError, match="write key: value"):
        check_keywords("disc_kwargs", {"learning_rate:1e-4": None}, Discriminator)


def test_not_a_mapping_is_refused():
    with pytest.raises(ValueError, match="must be a mapping"):
        check_keywords("disc_kwargs", [1, 2], Discriminator)


def test_a_class_that_takes_any_keyword_takes_every_key():
    class Open:
        def __init__(self, **kwargs):
            pass

    check_keywords("kwargs", {"anything": 1}, Open)
