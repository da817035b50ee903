"""Option types shared by the subcommands: a bad value is refused by argparse (exit 2) with a
message that names the value and the range allowed."""
import argparse
import math


def number(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text} must be a finite number")
    return value


def positive_float(text):
    value = number(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"{text} must be > 0")
    return value


def nonnegative_float(text):
    value = number(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"{text} must be >= 0")
    return value


def fraction_below_one(text):
    value = number(text)
    if not 0 <= value < 1:
        raise argparse.ArgumentTypeError(f"{text} must be in [0, 1)")
    return value


def positive_int(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text} must be >= 1")
    return value


def span_checked(parser, args, need_both=True):
    """--from and --to: both given where need_both, and from < to where both are."""
    if need_both and (args.t_from is None or args.t_to is None):
        parser.error(f"needs --from and --to (got {args.t_from}, {args.t_to})")
    if args.t_from is not None and args.t_to is not None and not args.t_to > args.t_from:
        parser.error(f"--from {args.t_from:g} --to {args.t_to:g}: needs 0 <= from < to")
