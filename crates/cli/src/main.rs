//! The `ambkit` command-line interface: parses arguments, dispatches to one module
//! per `<domain> <verb>`, renders errors, and maps outcomes to exit codes
//! (0 success, 1 analysis failed, 2 bad input). It holds no physics.

mod actuator;
mod args;
mod capacity;
mod design;
mod error;
mod field;
mod lgmss;
mod limits;
mod lti;
mod output;
mod quantity;
mod report;
mod rotor;
mod system;

use std::process::ExitCode;

use clap::{CommandFactory, FromArgMatches};

use crate::args::LgmssCommand;
use crate::args::{ActuatorCommand, CapacityCommand, Cli, Command, LtiCommand};
use crate::error::CliError;

/// The system allocator with a count of the bytes it holds, so that the domain crates'
/// memory checks refuse a request that would take the whole process past the memory
/// cap, not only one larger than the cap by itself.
#[global_allocator]
static ALLOCATOR: cap::Cap<std::alloc::System> = cap::Cap::new(std::alloc::System, usize::MAX);

fn live_bytes() -> u64 {
    ALLOCATOR.allocated() as u64
}

fn main() -> ExitCode {
    ambkit_lti::memory::count_live_bytes(live_bytes);
    // The sequential faer kernels are faster than its 2-thread default on the small
    // shared machines ambkit runs on (measured; see the lti benches).
    faer::set_global_parallelism(faer::Par::Seq);
    let cli = match parse() {
        Ok(cli) => cli,
        Err(err) => {
            let code = if err.use_stderr() { 2 } else { 0 };
            return match err.print() {
                // Help or version text that cannot be written (`--help > /dev/full`).
                Err(e) if code == 0 && e.kind() != std::io::ErrorKind::BrokenPipe => {
                    eprintln!("cannot write <stdout>: {e}");
                    ExitCode::from(1)
                }
                _ => ExitCode::from(code),
            };
        }
    };
    let result = limits::configure(cli.max_memory.as_deref(), cli.no_limits).and_then(|()| {
        let (inputs, outputs) = args::files(&cli.command);
        output::check_files(&inputs, &outputs)?;
        run(&cli)
    });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::BrokenPipe) => ExitCode::SUCCESS,
        Err(err) => {
            let code = err.exit_code();
            eprintln!("{:?}", miette::Report::new(error::Rendered::new(err)));
            ExitCode::from(code)
        }
    }
}

/// Parses the command line. Every option that takes a value accepts a negative
/// number (`--from -1`, `--yaw -30`): the value is then checked by the command, which
/// says what range is valid, instead of clap's advice to write `-- -1`.
fn parse() -> Result<Cli, clap::Error> {
    fn allow_negative(cmd: clap::Command) -> clap::Command {
        cmd.mut_args(|a| {
            if a.get_action().takes_values() && !a.is_positional() {
                a.allow_negative_numbers(true)
            } else {
                a
            }
        })
        .mut_subcommands(allow_negative)
    }
    let mut matches = allow_negative(Cli::command()).try_get_matches()?;
    Cli::from_arg_matches_mut(&mut matches)
}

fn run(cli: &Cli) -> Result<(), CliError> {
    match &cli.command {
        Command::Lti { command } => match command {
            LtiCommand::Eig(a) => lti::eig::run(a),
            LtiCommand::C2d(a) => lti::c2d::run(a),
            LtiCommand::Bode(a) => lti::bode::run(a),
            LtiCommand::Margins(a) => lti::margins::run(a),
            LtiCommand::Step(a) => lti::step::run(a),
        },
        Command::Actuator { command } => match command {
            ActuatorCommand::Analyze(a) => actuator::analyze::run(a),
            ActuatorCommand::ForceMap(a) => actuator::force_map::run(a),
            ActuatorCommand::Capacity(a) => capacity::actuator::run(a),
        },
        Command::Capacity { command } => match command {
            CapacityCommand::Table(a) => capacity::table::run(a),
        },
        Command::Design { command } => design::run(command),
        Command::Report(a) => report::run(a),
        Command::Lgmss { command } => match command {
            LgmssCommand::Model(a) => lgmss::model::run(a),
            LgmssCommand::Yaw(a) => lgmss::yaw::run(a),
            LgmssCommand::Control(a) => lgmss::control::run(a),
            LgmssCommand::Simulate(a) => lgmss::simulate::run(a),
        },
        Command::Field(a) => field::run(a),
        Command::Rotor { command } => rotor::run(command),
        Command::System { command } => system::run(command),
    }
}
