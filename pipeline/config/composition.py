"""Hydra's composition of `conf/`, and its errors as one line naming what to type instead.

Hydra reports a misspelt option, a key the config does not have or a value its override
grammar cannot read on several lines, and some of its hints do not work here (`+robot.mjcf=F`
adds a key the schema then refuses). Each becomes one line saying what to type. Hydra is
imported inside the functions: a DVC stage process, which reads params.yaml, never loads it.
"""

from __future__ import annotations

import difflib
from typing import Any

import yaml
from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import ConfigAttributeError, ConfigKeyError, OmegaConfBaseException

from pipeline.project import PROJECT_ROOT
from stages.errors import InputError

CONF = PROJECT_ROOT / "conf"
# Where Hydra's own message turns from the problem to its search path and documentation.
HYDRA_TAIL = ("Config search path:", "See https://hydra.cc")
MANDATORY = "???"  # OmegaConf's mark of a value the user must give
BRACKETS = set("[]{}()")


def compose_raw(name: str, overrides: list[str] | None = None) -> Any:
    """The config `name` of `conf/` composed by Hydra with the overrides (unvalidated)."""
    from hydra import compose as hydra_compose
    from hydra import initialize_config_dir
    from hydra.errors import HydraException

    overrides = list(overrides or [])
    try:
        with initialize_config_dir(str(CONF), version_base="1.3"):
            return hydra_compose(name, overrides=overrides)
    except (HydraException, OmegaConfBaseException) as error:
        raise InputError(composition_error(error, name, overrides)) from None


def group_options(group: str) -> list[str]:
    """The options of config group `group` (e.g. `hydra/launcher`) in conf/ and Hydra's plugins;
    [] for a group that does not exist."""
    from hydra import initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    with initialize_config_dir(str(CONF), version_base="1.3"):
        return sorted(GlobalHydra.instance().config_loader().get_group_options(group))


def parse_overrides(lines: list[str]) -> list[Any]:
    """Hydra's parsed overrides of `lines`; one that its grammar cannot read is an InputError
    that says how to quote it where quoting helps."""
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.errors import HydraException

    try:
        return OverridesParser.create().parse_overrides(lines)
    except HydraException as error:
        raise InputError(unreadable_override(lines, error)) from None


def no_option(line: str, group: str, option: str, options: list[str]) -> str:
    """The line for an option that config group `group` does not have."""
    return (f"config override {line!r}: {group} has no option {option!r}; "
            f"the options are {', '.join(options)}")


def hydra_lines(error: Exception) -> str:
    """Hydra's message on one line, without its search path and documentation link."""
    kept = []
    for line in str(error).splitlines():
        if line.strip().startswith(HYDRA_TAIL):
            break
        if line.strip() and set(line.strip()) != {"^"}:
            kept.append(line.strip())
    return " ".join(kept)


def unreadable_override(lines: list[str], error: Exception) -> str:
    """The line for an override Hydra's grammar cannot read: quoted if quotes make it readable
    (`#` and `;` are read only in quotes), else Hydra's own message."""
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.errors import HydraException

    parser = OverridesParser.create()

    def readable(line: str) -> bool:
        """Whether Hydra's grammar reads `line`."""
        try:
            parser.parse_overrides([line])
        except HydraException:
            return False
        return True

    for line in lines:
        if readable(line):
            continue
        key, sep, value = line.partition("=")
        if sep and value and not set(value) & (BRACKETS | {"'", '"'}):
            quoted = f"{key}=" + ",".join(f"'{part}'" for part in value.split(","))
            if readable(quoted):
                return (f"config override {line!r}: Hydra reads this value only in quotes; "
                        f"type \"{quoted}\" (the outer quotes keep the inner ones for Hydra)")
        return f"config override {line!r}: {hydra_lines(error)}"
    return f"config override: {hydra_lines(error)}"


def composition_error(error: Exception, name: str, overrides: list[str]) -> str:
    """The one line for Hydra's error composing config `name` with `overrides`."""
    from hydra.errors import MissingConfigException, OverrideParseException

    if isinstance(error, OverrideParseException):
        return unreadable_override(overrides, error)
    if isinstance(error, MissingConfigException) and error.options and error.missing_cfg_file:
        group, option = error.missing_cfg_file.rsplit("/", 1)
        line = _override_line(overrides, group) or f"{group}={option}"
        return no_option(line, group, option, list(error.options))
    message = str(error)
    key = message.split("'")[1] if message.startswith("Could not override '") else None
    if key and isinstance(error.__cause__, ConfigAttributeError | ConfigKeyError):
        return _unknown_key(name, overrides, key) or f"config: {hydra_lines(error)}"
    if key and "No match in the defaults list" in message:
        return _not_in_defaults(overrides, key) or f"config: {hydra_lines(error)}"
    return f"config: {hydra_lines(error)}"


def _parsed(overrides: list[str]) -> list[Any]:
    """The overrides parsed ([] when one is unreadable: composition reported that already)."""
    try:
        return parse_overrides(overrides)
    except InputError:
        return []


def _override_line(overrides: list[str], key: str) -> str | None:
    """The override of `overrides` that sets key or group `key`, as the user typed it."""
    found = [o.input_line for o in _parsed(overrides) if o.key_or_group == key]
    return found[0] if found else None


def _not_in_defaults(overrides: list[str], group: str) -> str | None:
    """`sweep=paper` for a group outside the defaults list: it is added with `+`."""
    line = _override_line(overrides, group)
    options = group_options(group)
    if not line or not options:
        return None
    option = line.partition("=")[2]
    if option in options:
        return (f"config override {line!r}: {group} is not in the defaults list, so it is "
                f"added, not chosen: type +{line}")
    return no_option(line, group, option, options) + f" (added with +{group}=OPTION)"


def _mandatory_keys(group: str, option: str) -> list[str]:
    """The keys option `option` of `group` leaves to the user (`???` in its YAML file)."""
    try:
        raw = yaml.safe_load((CONF / group / f"{option}.yaml").read_text())
    except (OSError, yaml.YAMLError):
        return []
    return [k for k, v in raw.items() if v == MANDATORY] if isinstance(raw, dict) else []


def _unknown_key(name: str, overrides: list[str], key: str) -> str | None:
    """`robot.mjcf=F` for a key the config lacks: the option of that name with its mandatory
    key (`robot=mjcf robot.path=F`), the key it resembles, or the keys there are."""
    line = _override_line(overrides, key)
    if not line:
        return None
    value = line.partition("=")[2]
    try:
        config = compose_raw(name, [o for o in overrides if o != line])
    except InputError:
        return None
    parts = key.split(".")
    depth = len(parts) - 1
    while depth and not isinstance(OmegaConf.select(config, ".".join(parts[:depth])),
                                   DictConfig):
        depth -= 1
    where, leaf = ".".join(parts[:depth]), parts[depth]
    node = OmegaConf.select(config, where) if where else config
    keys = [str(k) for k in node if k != "hydra"]
    start = f"config override {line!r}: {where or 'the config'} has no key {leaf!r}; "
    group = where.replace(".", "/")
    if where and leaf in group_options(group):
        typed = " ".join([f"{group}={leaf}"] + [
            f"{where}.{k}={value if i == 0 else k.upper()}"
            for i, k in enumerate(_mandatory_keys(group, leaf))])
        return start + f"{leaf} is an option of {group}: type {typed}"
    close = difflib.get_close_matches(leaf, keys, n=1)
    if close:
        meant = ".".join([*parts[:depth], close[0], *parts[depth + 1:]])
        return start + f"did you mean {meant}={value}?"
    return start + f"its keys are {', '.join(keys)}"
