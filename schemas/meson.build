# The contracts, installed for readers of our files: share/rubble/ (the binaries embed
# what they need themselves).
install_data('job.schema.json', 'result.schema.json', 'campaign.schema.json', 'schema.sql',
             'protocol.md', install_dir: get_option('datadir') / 'rubble')
