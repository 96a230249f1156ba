use anyhow::Result;
#[derive(clap::Args)]
pub struct ReproduceArgs {}
pub fn run(_a: ReproduceArgs) -> Result<()> {
    Ok(())
}
