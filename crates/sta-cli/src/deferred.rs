//! A command's arguments built only when that command is parsed or shown: most commands
//! flatten the whole design (plant, move, ansatz, limits, hoist …) into their arguments, and
//! building all fifteen commands' before parsing one was two thirds of `sta --version`'s
//! instructions. No equation of `docs/theory.md`: start-up cost only.
//!
//! The command's name, summary and examples stay on its variant of the command enum, applied
//! at once, so `sta --help` lists every command and an unknown name gets clap's suggestions;
//! parsing a command, `sta help X`, `sta X --help`, the completions and the man page build the
//! arguments (clap's `Command::defer`).

use std::ops::Deref;

use clap::{ArgMatches, Args, Command, FromArgMatches};

/// The arguments `T` of one command, added to its clap [`Command`] when it is built rather
/// than when the command tree is made.
#[derive(Debug, Clone)]
pub struct Deferred<T>(pub T);

impl<T> Deref for Deferred<T> {
    type Target = T;

    fn deref(&self) -> &T {
        &self.0
    }
}

/// Adds `T`'s arguments to the command `cmd` and keeps the summary and examples its variant
/// gave: an `Args` struct's doc comment sets the command's `about` too, which, built eagerly,
/// the variant's attributes (applied after the arguments) overrode.
fn build(cmd: Command, augment: fn(Command) -> Command) -> Command {
    let about = cmd.get_about().cloned();
    let long_about = cmd.get_long_about().cloned();
    let after_help = cmd.get_after_help().cloned();
    let mut cmd = augment(cmd);
    if let Some(about) = about {
        // the variant's doc comment sets both: a one-paragraph summary has no long form
        cmd = cmd.about(about);
        cmd = match long_about {
            Some(text) => cmd.long_about(text),
            None => cmd.long_about(None),
        };
    }
    if let Some(text) = after_help {
        cmd = cmd.after_help(text);
    }
    cmd
}

fn build_args<T: Args>(cmd: Command) -> Command {
    build(cmd, T::augment_args)
}

fn build_args_for_update<T: Args>(cmd: Command) -> Command {
    build(cmd, T::augment_args_for_update)
}

impl<T: Args> Args for Deferred<T> {
    fn group_id() -> Option<clap::Id> {
        T::group_id()
    }

    fn augment_args(cmd: Command) -> Command {
        cmd.defer(build_args::<T>)
    }

    fn augment_args_for_update(cmd: Command) -> Command {
        cmd.defer(build_args_for_update::<T>)
    }
}

impl<T: FromArgMatches> FromArgMatches for Deferred<T> {
    fn from_arg_matches(matches: &ArgMatches) -> Result<Self, clap::Error> {
        T::from_arg_matches(matches).map(Deferred)
    }

    fn from_arg_matches_mut(matches: &mut ArgMatches) -> Result<Self, clap::Error> {
        T::from_arg_matches_mut(matches).map(Deferred)
    }

    fn update_from_arg_matches(&mut self, matches: &ArgMatches) -> Result<(), clap::Error> {
        self.0.update_from_arg_matches(matches)
    }

    fn update_from_arg_matches_mut(&mut self, matches: &mut ArgMatches) -> Result<(), clap::Error> {
        self.0.update_from_arg_matches_mut(matches)
    }
}
