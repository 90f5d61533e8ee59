"""Reports made from results: text summaries now, figures and HTML later."""
